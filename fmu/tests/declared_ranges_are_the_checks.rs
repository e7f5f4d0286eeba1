//! The `min`/`max` attributes of the modelDescription are the FMU's own checks: for every Real
//! variable that declares one, `fmi2SetReal` accepts the bound itself (and reads it back) and
//! refuses the next double beyond it with fmi2Error, leaving the value as it was. The expected
//! variables do declare them, and the written XML carries them.

mod common;

use MultiContactDcm::fmi2_types::Status;
use MultiContactDcm::model_description::{DefaultExperiment, model_description};
use MultiContactDcm::variables::{VarType, variables};
use common::instance;

/// Sets `x` on variable `vr` in initialization mode of a fresh instance; the status and the
/// value read back after it.
fn set(vr: u32, x: f64) -> (Status, f64) {
    let mut inst = instance();
    assert_eq!(inst.setup_experiment(0.0, None), Status::Ok);
    assert_eq!(inst.enter_initialization_mode(), Status::Ok);
    let mut before = [0.0];
    assert_eq!(inst.get_real(&[vr], &mut before), Status::Ok);
    let status = inst.set_real(&[vr], &[x]);
    let mut after = [f64::NAN];
    if status == Status::Ok {
        assert_eq!(inst.get_real(&[vr], &mut after), Status::Ok);
    } else {
        // The Error state still answers the getters for parameters and inputs.
        let got = inst.get_real(&[vr], &mut after);
        if got == Status::Ok {
            assert_eq!(
                after[0].to_bits(),
                before[0].to_bits(),
                "a refused set changed it"
            );
        }
    }
    (status, after[0])
}

#[test]
fn every_declared_bound_is_accepted_and_the_next_value_beyond_refused() {
    let ranged: Vec<_> = variables()
        .iter()
        .filter(|v| v.min.is_some() || v.max.is_some())
        .collect();
    let names: Vec<&str> = ranged.iter().map(|v| v.name.as_str()).collect();
    for expected in [
        "margin",
        "plant.friction",
        "plant.massScale",
        "plant.comOffset.x",
        "plant.comOffset.z",
        "push.fx",
        "push.fz",
    ] {
        assert!(
            names.contains(&expected),
            "{expected} declares no range: {names:?}"
        );
    }
    for v in ranged {
        assert_eq!(v.ty, VarType::Real, "{}", v.name);
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            assert!(lo < hi, "{}: [{lo}, {hi}]", v.name);
        }
        if let Some(start) = &v.start {
            let s: f64 = start.parse().expect("Real start");
            assert!(v.min.is_none_or(|m| s >= m) && v.max.is_none_or(|m| s <= m));
        }
        for (bound, beyond) in [
            (v.min, v.min.map(f64::next_down)),
            (v.max, v.max.map(f64::next_up)),
        ] {
            let (Some(bound), Some(beyond)) = (bound, beyond) else {
                continue;
            };
            let (status, back) = set(v.vr, bound);
            assert_eq!(
                status,
                Status::Ok,
                "{} = {bound} (its bound) refused",
                v.name
            );
            assert_eq!(back.to_bits(), bound.to_bits(), "{}", v.name);
            let (status, _) = set(v.vr, beyond);
            assert_eq!(
                status,
                Status::Error,
                "{} = {beyond} (past its bound) accepted",
                v.name
            );
        }
    }
}

#[test]
fn the_model_description_writes_the_bounds() {
    let xml = model_description(&DefaultExperiment {
        start_time: 0.0,
        stop_time: 1.0,
        step_size: 0.001,
    });
    for v in variables()
        .iter()
        .filter(|v| v.min.is_some() || v.max.is_some())
    {
        let at = xml
            .find(&format!("name=\"{}\"", v.name))
            .unwrap_or_else(|| panic!("{} not in the XML", v.name));
        let element = &xml[at..at + xml[at..].find("</ScalarVariable>").expect("closed")];
        for (attr, value) in [("min", v.min), ("max", v.max)] {
            let written = format!(" {attr}=\"");
            match value {
                Some(m) => {
                    let i = element
                        .find(&written)
                        .unwrap_or_else(|| panic!("{}: no {attr}", v.name));
                    let rest = &element[i + written.len()..];
                    let text = &rest[..rest.find('"').expect("quoted")];
                    assert_eq!(text.parse::<f64>().expect("a double"), m, "{}", v.name);
                }
                None => assert!(!element.contains(&written), "{}: {attr} written", v.name),
            }
        }
    }
    // A variable without a range (K_xi > 0 is open) writes neither attribute.
    let at = xml.find("name=\"K_xi\"").expect("K_xi in the XML");
    let end = at + xml[at..].find("</ScalarVariable>").expect("closed");
    assert!(!xml[at..end].contains(" min=\"") && !xml[at..end].contains(" max=\""));
}
