//! What the top view shows, gathered from a plan: contact rectangles, support polygons,
//! stance VRPs and the paths, all projected to the x–y plane (m).

use mcdcm_planner::PlanJson;
use mcdcm_planner::plan_json::{EnvObjectJson, SampleJson};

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
    /// The environment's boxes and spheres (name, outline seen from above), clipped to
    /// [`ENV_MARGIN`] around the rest of the scene; the ground plane is not drawn.
    pub(crate) objects: Vec<(&'a str, Vec<P2>)>,
}

/// Environment objects are shown up to this far (m) beyond the stances and paths.
pub(crate) const ENV_MARGIN: f64 = 0.15;

/// The outline seen from above (projected along z) of an environment object; `None` for the
/// ground.
fn outline(o: &EnvObjectJson) -> Option<(&str, Vec<P2>)> {
    match o {
        EnvObjectJson::Ground { .. } => None,
        EnvObjectJson::Box {
            name,
            center,
            size,
            rotation: r,
        } => {
            let mut corners = Vec::with_capacity(8);
            for k in 0..8 {
                let h = [0, 1, 2].map(|a| {
                    let sign = if k >> a & 1 == 1 { 0.5 } else { -0.5 };
                    sign * size[a]
                });
                let world = [0, 1].map(|i| {
                    center[i] + r[3 * i] * h[0] + r[3 * i + 1] * h[1] + r[3 * i + 2] * h[2]
                });
                corners.push((world[0], world[1]));
            }
            Some((name.as_str(), convex_hull(&corners)))
        }
        EnvObjectJson::Sphere {
            name,
            center,
            radius,
        } => {
            let n = 64;
            let circle = (0..n)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / n as f64;
                    (center[0] + radius * a.cos(), center[1] + radius * a.sin())
                })
                .collect();
            Some((name.as_str(), circle))
        }
    }
}

/// Whether a point lies on the kept side of one clipping line.
type InsideTest = fn(P2, f64) -> bool;

/// The convex polygon `poly` clipped to the rectangle `[x0, x1] × [y0, y1]` (Sutherland–Hodgman).
fn clip(poly: &[P2], (x0, x1): (f64, f64), (y0, y1): (f64, f64)) -> Vec<P2> {
    let mut out: Vec<P2> = poly.to_vec();
    // Each edge: inside test and intersection with the line.
    let edges: [(InsideTest, f64, bool); 4] = [
        (|p, v| p.0 >= v, x0, true),
        (|p, v| p.0 <= v, x1, true),
        (|p, v| p.1 >= v, y0, false),
        (|p, v| p.1 <= v, y1, false),
    ];
    for (inside, v, vertical) in edges {
        let input = std::mem::take(&mut out);
        for (i, &p) in input.iter().enumerate() {
            let q = input[(i + 1) % input.len()];
            let cut = |a: P2, b: P2| {
                if vertical {
                    let s = (v - a.0) / (b.0 - a.0);
                    (v, a.1 + s * (b.1 - a.1))
                } else {
                    let s = (v - a.1) / (b.1 - a.1);
                    (a.0 + s * (b.0 - a.0), v)
                }
            };
            match (inside(p, v), inside(q, v)) {
                (true, true) => out.push(q),
                (true, false) => out.push(cut(p, q)),
                (false, true) => {
                    out.push(cut(p, q));
                    out.push(q);
                }
                (false, false) => {}
            }
        }
    }
    out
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
        for (index, o) in plan.environment.iter().enumerate() {
            let finite = match o {
                EnvObjectJson::Ground { height } => height.is_finite(),
                EnvObjectJson::Box {
                    center,
                    size,
                    rotation,
                    ..
                } => center
                    .iter()
                    .chain(size)
                    .chain(rotation)
                    .all(|v| v.is_finite()),
                EnvObjectJson::Sphere { center, radius, .. } => center
                    .iter()
                    .chain(std::iter::once(radius))
                    .all(|v| v.is_finite()),
            };
            if !finite {
                return Err(PlotError::NonFinite {
                    series: "environment".into(),
                    index,
                });
            }
        }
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
        let mut scene = Self {
            contacts,
            supports,
            vrps,
            com,
            dcm,
            vrp,
            swings,
            objects: Vec::new(),
        };
        let (xs, ys) = scene.extent();
        let (xr, yr) = (xs.span(), ys.span());
        let (xr, yr) = (
            (xr.min - ENV_MARGIN, xr.max + ENV_MARGIN),
            (yr.min - ENV_MARGIN, yr.max + ENV_MARGIN),
        );
        scene.objects = plan
            .environment
            .iter()
            .filter_map(outline)
            .map(|(name, poly)| (name, clip(&poly, xr, yr)))
            .filter(|(_, poly)| poly.len() >= 3)
            .collect();
        Ok(scene)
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
            .chain(self.swings.iter().flat_map(|s| s.1.iter()))
            .chain(self.objects.iter().flat_map(|o| o.1.iter()));
        for &(x, y) in all {
            xs.add(x);
            ys.add(y);
        }
        (xs, ys)
    }
}
