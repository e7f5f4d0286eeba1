//! What the top view shows, gathered from a plan: contact rectangles, support polygons,
//! stance VRPs and the paths, all projected to the x–y plane (m).

use mcdcm_planner::PlanJson;
use mcdcm_planner::plan_json::SampleJson;

use crate::error::PlotError;
use crate::extent::Extent;
use crate::footprint::contact_corners;
use crate::hull::convex_hull;
use crate::validate;

/// A point in the x–y plane (m).
pub(crate) type P2 = (f64, f64);

/// Stances with equal support polygons share one outline and one legend entry.
pub(crate) struct Support {
    pub(crate) stances: Vec<usize>,
    pub(crate) hull: Vec<P2>,
}

/// The top view's content.
pub(crate) struct Scene<'a> {
    /// Each contact once (name, limb, CoP rectangle), in order of appearance.
    pub(crate) contacts: Vec<(&'a str, &'a str, Vec<P2>)>,
    pub(crate) supports: Vec<Support>,
    /// Stance VRPs; stances at the same place (within 1 mm) are listed together.
    pub(crate) vrps: Vec<(P2, Vec<usize>)>,
    pub(crate) com: Vec<P2>,
    pub(crate) dcm: Vec<P2>,
    pub(crate) vrp: Vec<P2>,
    /// Swing paths (limb, points).
    pub(crate) swings: Vec<(&'a str, Vec<P2>)>,
}

impl<'a> Scene<'a> {
    /// Checks `plan` and projects it.
    pub(crate) fn new(plan: &'a PlanJson) -> Result<Self, PlotError> {
        validate::non_empty("stances", plan.stances.len())?;
        validate::non_empty("samples", plan.samples.len())?;
        for (i, st) in plan.stances.iter().enumerate() {
            let mut bad = st
                .contacts
                .iter()
                .map(|c| c.position.iter().chain(&c.rotation).any(|v| !v.is_finite()));
            if bad.any(|b| b) {
                return Err(PlotError::NonFinite {
                    series: "stances.contacts".into(),
                    index: i,
                });
            }
        }
        validate::finite("stances.vrp", plan.stances.iter().map(|s| &s.vrp[..]))?;
        validate::finite("samples.com", plan.samples.iter().map(|s| &s.com[..]))?;
        validate::finite("samples.dcm", plan.samples.iter().map(|s| &s.dcm[..]))?;
        validate::finite("samples.vrp", plan.samples.iter().map(|s| &s.vrp[..]))?;
        for (index, s) in plan.samples.iter().enumerate() {
            for (limb, p) in &s.ee {
                if p.is_some_and(|p| p.iter().any(|v| !v.is_finite())) {
                    return Err(PlotError::NonFinite {
                        series: format!("samples.ee.{limb}"),
                        index,
                    });
                }
            }
        }

        // Contacts (each once, in order of appearance) and their rectangles projected to x-y.
        let mut contacts: Vec<(&str, &str, Vec<P2>)> = Vec::new();
        let mut supports: Vec<Support> = Vec::new();
        for (i, st) in plan.stances.iter().enumerate() {
            let mut corners = Vec::new();
            for c in &st.contacts {
                let limb = plan
                    .robot
                    .limbs
                    .get(&c.limb)
                    .ok_or_else(|| PlotError::UnknownLimb {
                        contact: c.name.clone(),
                        limb: c.limb.clone(),
                    })?;
                let rect: Vec<P2> = contact_corners(c, limb)
                    .iter()
                    .map(|p| (p[0], p[1]))
                    .collect();
                corners.extend_from_slice(&rect);
                let seen = contacts.iter().any(|(n, _, r)| *n == c.name && r == &rect);
                if !seen {
                    contacts.push((&c.name, &c.limb, rect));
                }
            }
            let hull = convex_hull(&corners);
            match supports.iter_mut().find(|s| s.hull == hull) {
                Some(s) => s.stances.push(i),
                None => supports.push(Support {
                    stances: vec![i],
                    hull,
                }),
            }
        }
        // Stance VRPs, stances at the same place labelled together.
        let mut vrps: Vec<(P2, Vec<usize>)> = Vec::new();
        for (i, st) in plan.stances.iter().enumerate() {
            let p = (st.vrp[0], st.vrp[1]);
            match vrps
                .iter_mut()
                .find(|(q, _)| (q.0 - p.0).hypot(q.1 - p.1) < 1e-3)
            {
                Some((_, ids)) => ids.push(i),
                None => vrps.push((p, vec![i])),
            }
        }
        let path_of = |get: fn(&SampleJson) -> [f64; 3]| -> Vec<P2> {
            plan.samples.iter().map(get).map(|p| (p[0], p[1])).collect()
        };
        let com = path_of(|s| s.com);
        let dcm = path_of(|s| s.dcm);
        let vrp = path_of(|s| s.vrp);
        let swings: Vec<(&str, Vec<P2>)> = plan
            .swings
            .iter()
            .map(|sw| {
                let from_samples: Vec<P2> = plan
                    .samples
                    .iter()
                    .filter(|s| s.t >= sw.t_start && s.t <= sw.t_end)
                    .filter_map(|s| s.ee.get(&sw.limb).copied().flatten())
                    .map(|p| (p[0], p[1]))
                    .collect();
                let pts = if from_samples.len() >= 2 {
                    from_samples
                } else {
                    sw.points.iter().map(|p| (p[0], p[1])).collect()
                };
                (sw.limb.as_str(), pts)
            })
            .collect();
        Ok(Self {
            contacts,
            supports,
            vrps,
            com,
            dcm,
            vrp,
            swings,
        })
    }

    /// The x and y extents of everything in the scene (m).
    pub(crate) fn extent(&self) -> (Extent, Extent) {
        let (mut xs, mut ys) = (Extent::new(), Extent::new());
        let all = self
            .contacts
            .iter()
            .flat_map(|c| c.2.iter())
            .chain(self.supports.iter().flat_map(|s| s.hull.iter()))
            .chain(self.vrps.iter().map(|v| &v.0))
            .chain(self.com.iter().chain(&self.dcm).chain(&self.vrp))
            .chain(self.swings.iter().flat_map(|s| s.1.iter()));
        for &(x, y) in all {
            xs.add(x);
            ys.add(y);
        }
        (xs, ys)
    }
}
