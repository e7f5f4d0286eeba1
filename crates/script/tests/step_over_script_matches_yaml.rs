//! At the paper's values (radius 0.15 m, step 0.55 m) `scripts/step_over.rhai` builds the same
//! scenario as `scenarios/step_over.yaml`: stances, contacts (positions and frames to 1e-12),
//! VRPs, x_0, ξ_end, swings, planner parameters, environment — and the planner returns the
//! same durations and transitions (to 1e-9 s; the script computes the obstacle's x, which may
//! differ from the file's literal in the last bit). Other values change the geometry.

use std::path::Path;

use mcdcm_planner::{PlanOptions, load_scenario, plan};
use mcdcm_script::{Params, load_any};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn script_builds_the_yaml_scenario_and_plan() {
    let yaml = load_scenario(&root().join("scenarios/step_over.yaml")).unwrap();
    let script = load_any(&root().join("scripts/step_over.rhai"), &Params::new()).unwrap();
    assert_eq!(script.name, yaml.name);
    assert_eq!(script.seed, yaml.seed);
    assert_eq!(script.params, yaml.params);
    assert_eq!(script.robot, yaml.robot);
    assert_eq!(script.stances.len(), yaml.stances.len());
    for (i, (a, b)) in script.stances.iter().zip(&yaml.stances).enumerate() {
        assert_eq!(a.contacts.len(), b.contacts.len(), "stance {i}");
        for (ca, cb) in a.contacts.iter().zip(&b.contacts) {
            assert_eq!(ca.name, cb.name, "stance {i}");
            assert_eq!(ca.limb, cb.limb, "stance {i}");
            assert!(
                (ca.position - cb.position).norm() < 1e-12,
                "stance {i} {}",
                ca.name
            );
            assert!(
                (ca.rotation - cb.rotation).abs().max() < 1e-12,
                "stance {i} {}",
                ca.name
            );
        }
    }
    for (i, (a, b)) in script.vrps.iter().zip(&yaml.vrps).enumerate() {
        assert!((a - b).norm() < 1e-12, "vrp {i}: {a} vs {b}");
    }
    assert!((script.x0 - yaml.x0).norm() < 1e-12);
    assert!((script.xi_end - yaml.xi_end).norm() < 1e-12);
    assert_eq!(script.swings.len(), yaml.swings.len());
    for (a, b) in script.swings.iter().zip(&yaml.swings) {
        assert_eq!((a.limb, &a.from, &a.to), (b.limb, &b.from, &b.to));
        assert_eq!(a.via.len(), b.via.len());
        for (p, q) in a.via.iter().zip(&b.via) {
            assert!((p - q).norm() < 1e-12, "via {p} vs {q}");
        }
    }
    assert_eq!(script.environment.len(), yaml.environment.len());
    for (a, b) in script.environment.iter().zip(&yaml.environment) {
        use mcdcm_planner::EnvObject as E;
        match (a, b) {
            (E::Ground { height: h1 }, E::Ground { height: h2 }) => assert_eq!(h1, h2),
            (
                E::Sphere {
                    name: n1,
                    center: c1,
                    radius: r1,
                },
                E::Sphere {
                    name: n2,
                    center: c2,
                    radius: r2,
                },
            ) => {
                assert_eq!(n1, n2);
                assert!(
                    (c1 - c2).norm() < 1e-12 && (r1 - r2).abs() < 1e-12,
                    "{a:?} vs {b:?}"
                );
            }
            (
                E::Box {
                    name: n1,
                    center: c1,
                    size: s1,
                    rotation: q1,
                },
                E::Box {
                    name: n2,
                    center: c2,
                    size: s2,
                    rotation: q2,
                },
            ) => {
                assert_eq!(n1, n2);
                assert!(
                    (c1 - c2).norm() < 1e-12 && (s1 - s2).norm() < 1e-12,
                    "{a:?} vs {b:?}"
                );
                assert!((q1 - q2).abs().max() < 1e-12, "{a:?} vs {b:?}");
            }
            _ => panic!("different objects: {a:?} vs {b:?}"),
        }
    }
    assert_eq!(script.fixed_durations, yaml.fixed_durations);

    let pa = plan(&script, &PlanOptions::default(), &mut |_| {});
    let pb = plan(&yaml, &PlanOptions::default(), &mut |_| {});
    assert!(pa.feasible);
    assert_eq!(pa.durations.len(), pb.durations.len());
    for (a, b) in pa
        .durations
        .iter()
        .zip(&pb.durations)
        .chain(pa.transitions.iter().zip(&pb.transitions))
    {
        assert!(
            (a - b).abs() < 1e-9,
            "{:?} vs {:?}",
            pa.durations,
            pb.durations
        );
    }
    assert!((pa.total - pb.total).abs() < 1e-9);
}

#[test]
fn other_values_move_the_obstacle_and_the_front_foot() {
    let mut p = Params::new();
    p.insert("radius".into(), "0.12".into());
    p.insert("length".into(), "0.45".into());
    let s = load_any(&root().join("scripts/step_over.rhai"), &p).unwrap();
    let front = s.stances[3]
        .contacts
        .iter()
        .find(|c| c.name == "foot_r_front")
        .unwrap();
    assert!((front.position.x - 0.45).abs() < 1e-12);
    let via = &s.swings[0].via;
    assert!((via[0].z - 0.17).abs() < 1e-12, "swing height {}", via[0].z);
    assert!(
        (s.vrps[3].x - 0.25).abs() < 1e-12,
        "vrp over the obstacle {}",
        s.vrps[3].x
    );
}
