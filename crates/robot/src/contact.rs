//! Contacts and stances (Sec. V-A).

use nalgebra::{Matrix3, Vector3};

use crate::limb::Limb;

/// A contact c = (p_c, R_c) made by one limb.
#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    /// Name of the contact in the scenario, which identifies it across stances.
    pub name: String,
    /// The limb that makes it.
    pub limb: Limb,
    /// Contact point p_c in world coordinates (m).
    pub position: Vector3<f64>,
    /// Orientation R_c; its z axis is the surface normal pointing out of the surface.
    pub rotation: Matrix3<f64>,
}

/// A stance σ: a set of contacts, at most one per limb.
#[derive(Debug, Clone, PartialEq)]
pub struct Stance {
    /// The contacts, in the order they were given.
    pub contacts: Vec<Contact>,
}

impl Stance {
    /// The contact of `limb` in this stance, if it has one.
    pub fn contact_of(&self, limb: Limb) -> Option<&Contact> {
        self.contacts.iter().find(|c| c.limb == limb)
    }
}
