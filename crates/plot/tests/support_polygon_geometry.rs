//! Geometry behind the top view, against hand-derived values: a contact's CoP rectangle in
//! the world frame (R row-major, its first two columns span the surface) and the convex hull
//! of projected corners (counter-clockwise, interior and collinear points dropped). 1e-12.

use mcdcm_planner::plan_json::{ContactJson, LimbJson};
use mcdcm_plot::{contact_corners, convex_hull};

fn sole() -> LimbJson {
    LimbJson {
        joint_offset: [0.0; 3],
        q_min: [0.0; 3],
        q_max: [0.0; 3],
        v_max: [1.0; 3],
        mu: 0.5,
        fz_min: 0.0,
        fz_max: 900.0,
        tau_z_max: 10.0,
        cop_min: [-0.05, -0.035],
        cop_max: [0.11, 0.035],
    }
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
}

#[test]
fn flat_contact_corners_are_the_cop_box_about_the_position() {
    let c = ContactJson {
        name: "foot".into(),
        limb: "foot_r".into(),
        position: [0.55, -0.113, 0.0],
        rotation: [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
    };
    let k = contact_corners(&c, &sole());
    let want = [
        [0.50, -0.148, 0.0],
        [0.66, -0.148, 0.0],
        [0.66, -0.078, 0.0],
        [0.50, -0.078, 0.0],
    ];
    for (got, want) in k.iter().zip(want) {
        assert!(close(*got, want), "{got:?} vs {want:?}");
    }
}

#[test]
fn wall_contact_projects_to_a_segment() {
    // A hand on a wall facing −y: normal (0, −1, 0); surface axes x_c = (0, 0, 1), y_c = (1, 0, 0).
    // Row-major R = [x_c y_c n] = [[0, 1, 0], [0, 0, −1], [1, 0, 0]].
    let c = ContactJson {
        name: "wall".into(),
        limb: "hand_l".into(),
        position: [0.3, 0.5, 1.0],
        rotation: [0.0, 1.0, 0.0, 0.0, 0.0, -1.0, 1.0, 0.0, 0.0],
    };
    let k = contact_corners(&c, &sole());
    assert!(close(k[0], [0.3 - 0.035, 0.5, 1.0 - 0.05]), "{:?}", k[0]);
    assert!(close(k[2], [0.3 + 0.035, 0.5, 1.0 + 0.11]), "{:?}", k[2]);
    assert!(
        k.iter().all(|p| (p[1] - 0.5).abs() < 1e-12),
        "all corners on the wall plane y = 0.5"
    );
}

#[test]
fn hull_drops_interior_and_collinear_points() {
    let pts = [
        (0.0, 0.0),
        (1.0, 0.0),
        (0.5, 0.0),
        (1.0, 1.0),
        (0.0, 1.0),
        (0.5, 0.5),
        (0.2, 0.7),
    ];
    assert_eq!(
        convex_hull(&pts),
        vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
    );
    assert_eq!(convex_hull(&[(1.0, 2.0), (1.0, 2.0)]), vec![(1.0, 2.0)]);
    assert_eq!(
        convex_hull(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)]),
        vec![(0.0, 0.0), (2.0, 2.0)]
    );
}
