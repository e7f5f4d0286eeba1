//! A model's variable table: one [`Var`] per scalar variable, in value-reference order (the
//! value reference of a variable is its position, its ModelStructure index that plus one).
//! modelDescription.xml is written from the table ([`crate::xml::model_variables`]) and the
//! getters and setters dispatch through it.
//!
//! `Var<S, D>` is generic over the model's slot type `S` (where the value lives in the
//! instance) and over what else the model records per variable `D` (its ModelStructure
//! dependencies, say; `()` when there is nothing).

/// The scalar type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
    /// fmi2String.
    String,
    /// An Enumeration (set and got as fmi2Integer, FMI 2.0 §2.1.7).
    Enumeration,
}

impl VarType {
    /// The XML element name.
    pub fn name(self) -> &'static str {
        match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
        }
    }
}

/// One model variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Var<S, D = ()> {
    /// Structured name.
    pub name: String,
    /// Value reference (= index in the table).
    pub vr: u32,
    /// Type.
    pub ty: VarType,
    /// `parameter`, `input` or `output`.
    pub causality: &'static str,
    /// `fixed`, `continuous` or `discrete`.
    pub variability: &'static str,
    /// `exact` (parameters), `calculated` (outputs), none for inputs (FMI 2.0 forbids the
    /// attribute there: an input has a start value and its initial is implied).
    pub initial: Option<&'static str>,
    /// The start value as written in the XML (parameters and inputs).
    pub start: Option<String>,
    /// Unit, one of the model's unit table.
    pub unit: Option<&'static str>,
    /// Smallest value the model accepts, written as the `min` attribute (Real variables); the
    /// model may still reject values inside `[min, max]` that its own checks exclude.
    pub min: Option<f64>,
    /// Largest value the model accepts, written as the `max` attribute (Real variables).
    pub max: Option<f64>,
    /// Description.
    pub description: String,
    /// Where the value lives.
    pub slot: S,
    /// What else the model records of the variable.
    pub deps: D,
}

impl<S, D> Var<S, D> {
    /// The 1-based ModelStructure index.
    pub fn index(&self) -> usize {
        self.vr as usize + 1
    }
}

/// A table under construction: [`Table::push`] gives each variable the next value reference.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table<S, D = ()>(pub Vec<Var<S, D>>);

impl<S, D> Table<S, D> {
    /// An empty table.
    pub fn new() -> Self {
        Table(Vec::new())
    }

    /// Appends `v` with the value reference of its position.
    pub fn push(&mut self, mut v: Var<S, D>) {
        v.vr = self.0.len() as u32;
        self.0.push(v);
    }
}

impl<S, D: Default> Table<S, D> {
    /// Appends a variable with the next value reference, no `min` or `max` and the default
    /// `deps`.
    #[allow(clippy::too_many_arguments)]
    pub fn add(
        &mut self,
        name: String,
        ty: VarType,
        causality: &'static str,
        variability: &'static str,
        initial: Option<&'static str>,
        start: Option<String>,
        unit: Option<&'static str>,
        description: String,
        slot: S,
    ) {
        self.push(Var {
            name,
            vr: 0,
            ty,
            causality,
            variability,
            initial,
            start,
            unit,
            min: None,
            max: None,
            description,
            slot,
            deps: D::default(),
        });
    }

    /// Appends a continuous Real output, calculated.
    pub fn real_output(
        &mut self,
        name: String,
        unit: Option<&'static str>,
        description: String,
        slot: S,
    ) {
        self.add(
            name,
            VarType::Real,
            "output",
            "continuous",
            Some("calculated"),
            None,
            unit,
            description,
            slot,
        );
    }
}

/// The variable of value reference `vr` in `table`.
pub fn by_vr<S, D>(table: &[Var<S, D>], vr: u32) -> Option<&Var<S, D>> {
    table.get(vr as usize)
}

/// The variable named `name` in `table`.
pub fn by_name<'a, S, D>(table: &'a [Var<S, D>], name: &str) -> Option<&'a Var<S, D>> {
    table.iter().find(|v| v.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn var(name: &str, slot: u8) -> Var<u8> {
        Var {
            name: name.into(),
            vr: 99,
            ty: VarType::Real,
            causality: "output",
            variability: "continuous",
            initial: Some("calculated"),
            start: None,
            unit: None,
            min: None,
            max: None,
            description: String::new(),
            slot,
            deps: (),
        }
    }

    #[test]
    fn push_numbers_the_variables_by_position_and_lookups_find_them() {
        let mut t = Table::new();
        t.push(var("a", 7));
        t.push(var("b", 8));
        assert_eq!((t.0[0].vr, t.0[1].vr), (0, 1));
        assert_eq!(t.0[1].index(), 2);
        assert_eq!(by_vr(&t.0, 1).map(|v| v.slot), Some(8));
        assert_eq!(by_vr(&t.0, 2), None);
        assert_eq!(by_name(&t.0, "a").map(|v| v.vr), Some(0));
        assert_eq!(by_name(&t.0, "c"), None);
        assert_eq!(VarType::Enumeration.name(), "Enumeration");
    }
}
