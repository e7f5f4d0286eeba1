//! The Gauss–Seidel order from the FMUs' declared output dependencies, on small synthetic
//! systems: a plant whose outputs depend on no input goes after the controller that reads it
//! (whatever the document order), an absent `dependencies` counts as every input, a chain
//! is ordered source first, and an algebraic loop is cut at its first component with the
//! connection into it delayed.

mod common;

use common::{ComponentSpec, Connectors, model_description, scratch, ssd, var, write_ssp};
use mcdcm_cosim::{Order, System};

/// Loads a system of components (name, source, md, connectors) and connections.
fn system(
    name: &str,
    comps: &[(&str, &str, String, Connectors)],
    conns: &[(&str, &str, &str, &str)],
) -> System {
    let dir = scratch(name);
    let listed: Vec<ComponentSpec> = comps.iter().map(|(n, s, _, c)| (*n, *s, *c)).collect();
    let fmus: Vec<(&str, String)> = comps.iter().map(|(_, s, md, _)| (*s, md.clone())).collect();
    write_ssp(&dir, &ssd(&listed, conns), &fmus);
    let s = System::load(&dir).expect("loads");
    let _ = std::fs::remove_dir_all(dir);
    s
}

fn names(s: &System, o: &Order) -> Vec<String> {
    o.components
        .iter()
        .map(|&c| s.units[c].name.clone())
        .collect()
}

/// y = f(u) with the given dependencies attribute of y.
fn siso(name: &str, deps: Option<&str>) -> String {
    model_description(
        name,
        &[
            var("u", "input", "Real", None),
            var("y", "output", "Real", deps),
        ],
    )
}

const IO: &[(&str, &str, &str)] = &[("u", "input", "Real"), ("y", "output", "Real")];

#[test]
fn the_feedthrough_free_plant_goes_after_its_controller() {
    for (first, second) in [("plant", "controller"), ("controller", "plant")] {
        let md = |n: &str| {
            if n == "plant" {
                siso("P", Some(""))
            } else {
                siso("C", Some("1"))
            }
        };
        let s = system(
            &format!("pc-{first}"),
            &[
                (first, "a.fmu", md(first), IO),
                (second, "b.fmu", md(second), IO),
            ],
            &[
                ("plant", "y", "controller", "u"),
                ("controller", "y", "plant", "u"),
            ],
        );
        let o = Order::of(&s);
        assert_eq!(
            names(&s, &o),
            ["controller", "plant"],
            "document order {first}, {second}"
        );
        assert!(o.delayed.is_empty(), "no algebraic loop: {o:?}");
        // The plant's output is feedthrough-free, the controller's is not.
        for (l, ft) in s.links.iter().zip(&o.feedthrough) {
            assert_eq!(*ft, s.units[l.from].name == "controller", "{l:?}");
        }
    }
}

#[test]
fn absent_dependencies_mean_every_input_and_unconnected_inputs_do_not_count() {
    // B's y has no dependencies attribute: it depends on u, so A (reading it) comes after B.
    let s = system(
        "absent",
        &[
            ("a", "a.fmu", siso("A", Some("")), IO),
            ("b", "b.fmu", siso("B", None), IO),
        ],
        &[("a", "y", "b", "u"), ("b", "y", "a", "u")],
    );
    assert_eq!(names(&s, &Order::of(&s)), ["b", "a"]);
    // Unconnected input: y depends on u but u has no source, so y is feedthrough-free here.
    let s = system(
        "unconnected",
        &[
            ("a", "a.fmu", siso("A", None), IO),
            ("b", "b.fmu", siso("B", None), IO),
        ],
        &[("b", "y", "a", "u")],
    );
    let o = Order::of(&s);
    assert_eq!(o.feedthrough, [false]);
    assert_eq!(names(&s, &o), ["a", "b"], "no constraint: document order");
}

#[test]
fn a_chain_is_ordered_from_its_source() {
    // c -> b -> a, each passing its input straight through; document order a, b, c.
    let s = system(
        "chain",
        &[
            ("a", "a.fmu", siso("A", Some("1")), IO),
            ("b", "b.fmu", siso("B", Some("1")), IO),
            ("c", "c.fmu", siso("C", Some("")), IO),
        ],
        &[("c", "y", "b", "u"), ("b", "y", "a", "u")],
    );
    let o = Order::of(&s);
    // c's y is feedthrough-free, so only b -> a constrains: b before a; c is free.
    assert_eq!(names(&s, &o), ["b", "a", "c"]);
    assert_eq!(o.feedthrough, [false, true]);
}

#[test]
fn an_algebraic_loop_is_cut_at_its_first_component() {
    let s = system(
        "loop",
        &[
            ("a", "a.fmu", siso("A", Some("1")), IO),
            ("b", "b.fmu", siso("B", Some("1")), IO),
        ],
        &[("a", "y", "b", "u"), ("b", "y", "a", "u")],
    );
    let o = Order::of(&s);
    assert_eq!(names(&s, &o), ["a", "b"]);
    // The connection into a (from b) is the delayed one: link index 1.
    assert_eq!(o.delayed, [1]);
}
