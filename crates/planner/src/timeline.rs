//! Which contact each limb holds when, and its end-effector reference p_d(t) (Sec. V-B).

use mcdcm_robot::{LIMB_COUNT, Limb, Stance};
use nalgebra::Vector3;

use crate::scenario::Scenario;
use crate::swing::Swing;

/// A phase of one limb's reference.
#[derive(Debug, Clone, PartialEq)]
pub enum LimbPhase {
    /// The limb holds a contact: p_d(t) = p_c.
    Hold {
        /// Name of the contact.
        contact: String,
        /// Index of its first stance.
        first_stance: usize,
        /// Index of its last stance.
        last_stance: usize,
        /// Contact point (m).
        position: Vector3<f64>,
        /// Start of the hold (s).
        t_start: f64,
        /// End of the hold (s).
        t_end: f64,
    },
    /// The limb moves between two contacts, eq. (22).
    Swing {
        /// Contact it leaves.
        from: String,
        /// Contact it reaches.
        to: String,
        /// The interpolation.
        swing: Swing,
    },
}

/// The end-effector references of all limbs for one set of transition times.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Timeline {
    /// Phases of each limb in time order, indexed by [`Limb::index`]. Before its first contact
    /// and after its last one a limb has no reference.
    pub phases: [Vec<LimbPhase>; LIMB_COUNT],
    /// Number of stances N.
    pub stance_count: usize,
}

impl Timeline {
    /// Builds the timeline of a scenario for the transition times `transitions`
    /// (t_{σi→σi+1}, N − 1 of them) and the total duration `total` (s).
    pub fn build(scenario: &Scenario, transitions: &[f64], total: f64) -> Timeline {
        let stances: &[Stance] = &scenario.stances;
        let n = stances.len();
        let stance_start = |i: usize| if i == 0 { 0.0 } else { transitions[i - 1] };
        let stance_end = |i: usize| if i + 1 == n { total } else { transitions[i] };
        let mut timeline = Timeline {
            stance_count: n,
            ..Timeline::default()
        };
        for limb in Limb::ALL {
            let phases = &mut timeline.phases[limb.index()];
            let mut i = 0;
            while i < n {
                let Some(c) = stances[i].contact_of(limb) else {
                    i += 1;
                    continue;
                };
                let mut j = i;
                while j + 1 < n
                    && stances[j + 1]
                        .contact_of(limb)
                        .is_some_and(|d| d.name == c.name)
                {
                    j += 1;
                }
                let hold = LimbPhase::Hold {
                    contact: c.name.clone(),
                    first_stance: i,
                    last_stance: j,
                    position: c.position,
                    t_start: stance_start(i),
                    t_end: stance_end(j),
                };
                if let Some(LimbPhase::Hold {
                    contact,
                    position,
                    t_end,
                    ..
                }) = phases.last()
                {
                    let mut points = vec![*position];
                    points.extend_from_slice(scenario.swing_via(limb, contact, &c.name));
                    points.push(c.position);
                    let v_max = scenario.robot.limb(limb).v_max;
                    let swing = Swing::new(points, *t_end, stance_start(i), &v_max);
                    phases.push(LimbPhase::Swing {
                        from: contact.clone(),
                        to: c.name.clone(),
                        swing,
                    });
                }
                phases.push(hold);
                i = j + 1;
            }
        }
        timeline
    }

    /// Reference position of `limb` at `t`, or `None` when the limb has no reference then.
    /// Phases are half-open, [start, end), like the stances: at a transition time the later
    /// stance is active. The last phase of the plan also covers its end.
    pub fn reference(&self, limb: Limb, t: f64) -> Option<Vector3<f64>> {
        for phase in &self.phases[limb.index()] {
            match phase {
                LimbPhase::Hold {
                    position,
                    t_start,
                    t_end,
                    last_stance,
                    ..
                } => {
                    let open_end = *last_stance + 1 == self.stance_count;
                    if t >= *t_start && (t < *t_end || (open_end && t <= *t_end)) {
                        return Some(*position);
                    }
                }
                LimbPhase::Swing { swing, .. } => {
                    if t >= swing.t_start && t < swing.t_end {
                        return Some(swing.position(t));
                    }
                }
            }
        }
        None
    }

    /// All swings of all limbs, with their limb.
    pub fn swings(&self) -> impl Iterator<Item = (Limb, &String, &String, &Swing)> {
        Limb::ALL.into_iter().flat_map(move |limb| {
            self.phases[limb.index()]
                .iter()
                .filter_map(move |p| match p {
                    LimbPhase::Swing { from, to, swing } => Some((limb, from, to, swing)),
                    LimbPhase::Hold { .. } => None,
                })
        })
    }
}
