//! The Gauss–Seidel order of the components, from the FMUs' declared output dependencies.
//!
//! A connected output y of component A is *direct-feedthrough* when `ModelStructure/Outputs`
//! lists, among y's `dependencies`, an input of A that is itself connected (an absent
//! `dependencies` attribute counts as every input); otherwise y is *direct-feedthrough-free*:
//! its value at a communication point t_k is fixed once A has reached t_k, whatever A's inputs
//! at t_k are. A connection A.y → B.u with y direct-feedthrough puts A before B. The order is
//! the topological order of that graph, ties broken by document order (so it is
//! deterministic); a cycle (an algebraic loop) is broken at the first remaining component in
//! document order, and the connections into it from the rest of the cycle are *delayed*: they
//! carry the value read at the previous pass (the previous communication point while
//! stepping).

use crate::system::{Link, System};

/// The evaluation order of a system.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Order {
    /// Component indices, in order.
    pub components: Vec<usize>,
    /// For each link (as in [`System::links`]): whether its source output is
    /// direct-feedthrough.
    pub feedthrough: Vec<bool>,
    /// Links whose destination comes before their (direct-feedthrough) source: the algebraic
    /// loops' cut, one-step delayed in Gauss–Seidel.
    pub delayed: Vec<usize>,
}

/// Whether the source output of `link` is direct-feedthrough in `system`.
pub fn is_feedthrough(system: &System, link: &Link) -> bool {
    let md = &system.units[link.from].md;
    system
        .links
        .iter()
        .filter(|l| l.to == link.from)
        .any(|l| md.depends_on(link.from_var, l.to_var))
}

impl Order {
    /// The order of `system`'s components.
    pub fn of(system: &System) -> Order {
        let n = system.units.len();
        let feedthrough: Vec<bool> = system
            .links
            .iter()
            .map(|l| is_feedthrough(system, l))
            .collect();
        let mut placed = vec![false; n];
        let mut components = Vec::with_capacity(n);
        let mut delayed = Vec::new();
        while components.len() < n {
            // Incoming direct-feedthrough edges from components not yet placed.
            let waiting = |c: usize, placed: &[bool]| {
                system
                    .links
                    .iter()
                    .zip(&feedthrough)
                    .any(|(l, &ft)| ft && l.to == c && !placed[l.from])
            };
            let next = (0..n).find(|&c| !placed[c] && !waiting(c, &placed));
            let c = match next {
                Some(c) => c,
                None => {
                    // An algebraic loop: cut it at the first remaining component.
                    let c = (0..n).find(|&c| !placed[c]).expect("components remain");
                    for (i, (l, &ft)) in system.links.iter().zip(&feedthrough).enumerate() {
                        if ft && l.to == c && !placed[l.from] {
                            delayed.push(i);
                        }
                    }
                    c
                }
            };
            placed[c] = true;
            components.push(c);
        }
        delayed.sort_unstable();
        Order {
            components,
            feedthrough,
            delayed,
        }
    }

    /// The components' names in order, `a -> b -> c`.
    pub fn describe(&self, system: &System) -> String {
        self.components
            .iter()
            .map(|&c| system.units[c].name.as_str())
            .collect::<Vec<_>>()
            .join(" -> ")
    }
}
