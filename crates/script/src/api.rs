//! The scenario API registered into the engine: `scenario(name)` and the `Scenario` methods,
//! limb helpers, `param(...)` and `s.plan()`. Every function returns
//! `Result<_, Box<EvalAltResult>>`, so no error leaves a script as a panic.

use std::cell::RefCell;
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;
use std::rc::Rc;
use std::time::Instant;

use mcdcm_planner::scenario::EnvSpec;
use mcdcm_planner::{PlanOptions, SolverKind, plan};
use rhai::{
    Array, Dynamic, Engine, EvalAltResult, FLOAT, INT, ImmutableString, Map, NativeCallContext,
};

use crate::builder::{ScenarioBuilder, rpy_deg_of};
use crate::geometry::{Orientation, Vec3, finite, num, rt, type_err};
use crate::limits::Limits;
use crate::plan_result::PlanResult;

/// State shared by the functions of one script run.
#[derive(Debug)]
pub(crate) struct RunState {
    /// The script file (anchors the robot path, names the scenario's file).
    pub path: PathBuf,
    /// `--param` values by name.
    pub params: BTreeMap<String, String>,
    /// Names the script asked for with `param(...)`.
    pub asked: BTreeSet<String>,
    /// `plan()` calls so far.
    pub plans: usize,
    /// Wall-clock time of the `plan()` calls so far (s).
    pub plan_seconds: f64,
    /// The longest `plan()` call so far (s).
    pub longest_plan_seconds: f64,
    /// The limits in force.
    pub limits: Limits,
    /// When the run started.
    pub start: Instant,
}

pub(crate) type Shared = Rc<RefCell<RunState>>;

fn strings(a: &Array, what: &str) -> Result<Vec<String>, Box<EvalAltResult>> {
    a.iter()
        .map(|v| {
            v.clone()
                .into_string()
                .map_err(|t| type_err(&format!("a contact name (string) in {what}"), t))
        })
        .collect()
}

fn points(a: &Array) -> Result<Vec<Vec3>, Box<EvalAltResult>> {
    a.iter()
        .map(|v| {
            v.clone()
                .try_cast::<Vec3>()
                .ok_or_else(|| type_err("a Vec3 via point", v.type_name()))
        })
        .collect()
}

/// The limb of the other side: `foot_r` ↔ `foot_l`, `hand_r` ↔ `hand_l`.
pub fn other_side(limb: &str) -> Option<&'static str> {
    Some(match limb {
        "foot_r" => "foot_l",
        "foot_l" => "foot_r",
        "hand_r" => "hand_l",
        "hand_l" => "hand_r",
        _ => return None,
    })
}

type R<T> = Result<T, Box<EvalAltResult>>;

/// Registers the scenario API.
pub(crate) fn register(engine: &mut Engine, state: &Shared) {
    engine.register_type_with_name::<ScenarioBuilder>("Scenario");

    engine.register_fn(
        "scenario",
        |ctx: NativeCallContext, name: &str| -> R<ScenarioBuilder> {
            if name.is_empty() {
                return Err(rt("a scenario needs a non-empty name"));
            }
            Ok(ScenarioBuilder::new(name, ctx.call_position()))
        },
    );
    engine.register_fn("describe", |s: &mut ScenarioBuilder, text: &str| {
        s.spec.description = Some(text.to_string());
    });
    engine.register_fn(
        "robot",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, path: &str| -> R<()> {
            let p = std::path::Path::new(path);
            if p.is_absolute()
                || !matches!(p.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"))
            {
                return Err(rt(format!(
                    "robot file '{path}': give a relative path to a .yaml robot file \
                     (relative to the script's folder)"
                )));
            }
            s.spec.robot = path.to_string();
            s.origins.retain(|(f, _)| f != "robot");
            s.origins.push(("robot".into(), ctx.call_position()));
            Ok(())
        },
    );
    engine.register_fn("seed", |s: &mut ScenarioBuilder, seed: INT| -> R<()> {
        if seed < 0 {
            return Err(rt(format!("the seed must be ≥ 0, got {seed}")));
        }
        s.spec.seed = seed as u64;
        Ok(())
    });
    engine.register_fn(
        "planner",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, m: Map| -> R<()> {
            s.set_planner(ctx.call_position(), m)
        },
    );
    engine.register_fn(
        "robot_param",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, key: &str, v: Dynamic| -> R<()> {
            let v = num(&v, key)?;
            s.set_robot_param(ctx.call_position(), None, key, v)
        },
    );
    engine.register_fn(
        "limb_param",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         limb: &str,
         key: &str,
         v: Dynamic|
         -> R<()> {
            let v = num(&v, key)?;
            s.set_robot_param(ctx.call_position(), Some(limb), key, v)
        },
    );

    // Environment.
    engine.register_fn(
        "ground",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, h: Dynamic| -> R<()> {
            let height = num(&h, "the ground height")?;
            s.add_env(ctx.call_position(), EnvSpec::Ground { height })
        },
    );
    engine.register_fn(
        "box",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         name: &str,
         center: Vec3,
         size: Vec3|
         -> R<()> {
            s.add_env(
                ctx.call_position(),
                EnvSpec::Box {
                    name: name.into(),
                    center: center.0.into(),
                    size: size.0.into(),
                    rpy_deg: [0.0; 3],
                },
            )
        },
    );
    engine.register_fn(
        "box",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         name: &str,
         center: Vec3,
         size: Vec3,
         o: Orientation|
         -> R<()> {
            s.add_env(
                ctx.call_position(),
                EnvSpec::Box {
                    name: name.into(),
                    center: center.0.into(),
                    size: size.0.into(),
                    rpy_deg: rpy_deg_of(&o),
                },
            )
        },
    );
    engine.register_fn(
        "sphere",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         name: &str,
         center: Vec3,
         radius: Dynamic|
         -> R<()> {
            let radius = num(&radius, "the radius")?;
            s.add_env(
                ctx.call_position(),
                EnvSpec::Sphere {
                    name: name.into(),
                    center: center.0.into(),
                    radius,
                },
            )
        },
    );
    engine.register_fn("top_of", |center: Vec3, size: Vec3| {
        Vec3(center.0 + nalgebra::Vector3::new(0.0, 0.0, size.0.z / 2.0))
    });

    // Contacts and stances.
    engine.register_fn(
        "contact",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         name: &str,
         limb: &str,
         p: Vec3|
         -> R<ImmutableString> {
            s.add_contact(ctx.call_position(), name, limb, p, None)
                .map(Into::into)
        },
    );
    engine.register_fn(
        "contact",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         name: &str,
         limb: &str,
         p: Vec3,
         o: Orientation|
         -> R<ImmutableString> {
            s.add_contact(ctx.call_position(), name, limb, p, Some(o))
                .map(Into::into)
        },
    );
    engine.register_fn(
        "position_of",
        |s: &mut ScenarioBuilder, name: &str| -> R<Vec3> {
            Ok(Vec3(s.contact(name)?.position.into()))
        },
    );
    engine.register_fn(
        "limb_of",
        |s: &mut ScenarioBuilder, name: &str| -> R<ImmutableString> {
            Ok(s.contact(name)?.limb.clone().into())
        },
    );
    // Each stance form with VRPs, and without them (the planner places those).
    engine.register_fn(
        "stance",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, names: Array, vrp: Vec3| -> R<()> {
            let names = strings(&names, "a stance")?;
            s.add_stance(ctx.call_position(), names, Some(vrp))
        },
    );
    engine.register_fn(
        "stance",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, names: Array| -> R<()> {
            let names = strings(&names, "a stance")?;
            s.add_stance(ctx.call_position(), names, None)
        },
    );
    engine.register_fn(
        "release",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, name: &str, vrp: Vec3| -> R<()> {
            s.release(ctx.call_position(), name, Some(vrp))
        },
    );
    engine.register_fn(
        "release",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, name: &str| -> R<()> {
            s.release(ctx.call_position(), name, None)
        },
    );
    engine.register_fn(
        "attach",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, name: &str, vrp: Vec3| -> R<()> {
            s.attach(ctx.call_position(), name, Some(vrp))
        },
    );
    engine.register_fn(
        "attach",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, name: &str| -> R<()> {
            s.attach(ctx.call_position(), name, None)
        },
    );
    engine.register_fn(
        "step",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         from: &str,
         to: &str,
         vrp_swing: Vec3,
         vrp_after: Vec3|
         -> R<()> {
            s.step(
                ctx.call_position(),
                from,
                to,
                Some(vrp_swing),
                Some(vrp_after),
            )
        },
    );
    engine.register_fn(
        "step",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, from: &str, to: &str| -> R<()> {
            s.step(ctx.call_position(), from, to, None, None)
        },
    );
    engine.register_fn(
        "swing",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         from: &str,
         to: &str,
         via: Array|
         -> R<()> {
            let via = points(&via)?;
            s.add_swing(ctx.call_position(), from, to, via)
        },
    );
    engine.register_fn(
        "swing_lift",
        |ctx: NativeCallContext,
         s: &mut ScenarioBuilder,
         from: &str,
         to: &str,
         height: Dynamic|
         -> R<()> {
            let h = finite(num(&height, "the lift height")?, "the lift height")?;
            let up = nalgebra::Vector3::new(0.0, 0.0, h);
            let a = Vec3(nalgebra::Vector3::from(s.contact(from)?.position) + up);
            let b = Vec3(nalgebra::Vector3::from(s.contact(to)?.position) + up);
            s.add_swing(ctx.call_position(), from, to, vec![a, b])
        },
    );
    engine.register_fn(
        "x0",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, v: Vec3| {
            s.spec.x0 = Some(v.0.into());
            s.origins.push(("x0".into(), ctx.call_position()));
        },
    );
    engine.register_fn(
        "xi_end",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, v: Vec3| {
            s.spec.xi_end = Some(v.0.into());
            s.origins.push(("xi_end".into(), ctx.call_position()));
        },
    );
    engine.register_fn(
        "durations",
        |ctx: NativeCallContext, s: &mut ScenarioBuilder, d: Array| -> R<()> {
            let d = d
                .iter()
                .map(|v| num(v, "a duration (s)"))
                .collect::<R<Vec<f64>>>()?;
            s.spec.durations = Some(d);
            s.origins.push(("durations".into(), ctx.call_position()));
            Ok(())
        },
    );
    engine.register_get("stance_count", |s: &mut ScenarioBuilder| {
        s.spec.stances.len() as INT
    });
    engine.register_get("name", |s: &mut ScenarioBuilder| s.spec.name.clone());
    engine.register_fn("vrp", |s: &mut ScenarioBuilder, i: INT| -> R<Vec3> {
        let n = s.spec.stances.len();
        let i = usize::try_from(i)
            .map_err(|_| rt(format!("stance index {i} is out of range 0..{n}")))?;
        s.vrp(i).map(|v| Vec3(v.into()))
    });
    engine.register_fn(
        "set_vrp",
        |s: &mut ScenarioBuilder, i: INT, v: Vec3| -> R<()> {
            let n = s.spec.stances.len();
            let st = usize::try_from(i)
                .ok()
                .and_then(|i| s.spec.stances.get_mut(i))
                .ok_or_else(|| rt(format!("stance index {i} is out of range 0..{n}")))?;
            st.vrp = Some(v.0.into());
            Ok(())
        },
    );
    engine.register_fn("to_string", |s: &mut ScenarioBuilder| {
        format!(
            "scenario '{}' ({} stances)",
            s.spec.name,
            s.spec.stances.len()
        )
    });
    engine.register_fn("to_debug", |s: &mut ScenarioBuilder| {
        format!(
            "scenario '{}' ({} stances)",
            s.spec.name,
            s.spec.stances.len()
        )
    });

    // Limbs.
    engine.register_fn("other_side", |limb: &str| -> R<ImmutableString> {
        other_side(limb).map(Into::into).ok_or_else(|| {
            rt(format!(
                "unknown limb '{limb}' (expected foot_r, foot_l, hand_r or hand_l)"
            ))
        })
    });
    engine.register_fn("side_sign", |limb: &str| -> R<FLOAT> {
        match limb {
            "foot_r" | "hand_r" => Ok(-1.0),
            "foot_l" | "hand_l" => Ok(1.0),
            _ => Err(rt(format!(
                "unknown limb '{limb}' (expected foot_r, foot_l, hand_r or hand_l)"
            ))),
        }
    });

    // The planning model of a robot file, for scripts that fit a scenario to the robot.
    let st = state.clone();
    engine.register_fn("robot_model", move |path: &str| -> R<Map> {
        let p = std::path::Path::new(path);
        if p.is_absolute()
            || !matches!(p.extension().and_then(|e| e.to_str()), Some("yaml" | "yml"))
        {
            return Err(rt(format!(
                "robot_model('{path}'): give a relative path to a .yaml robot file \
                 (relative to the script's folder)"
            )));
        }
        let script = st.borrow().path.clone();
        let full = script.parent().unwrap_or(std::path::Path::new(".")).join(p);
        let model = mcdcm_robot::load_robot(&full).map_err(|e| rt(e.to_string()))?;
        Ok(robot_model_map(&model))
    });

    // Parameters.
    let st = state.clone();
    engine.register_fn("param", move |name: &str, default: INT| -> R<INT> {
        typed_param(&st, name, default, "an integer", |_: &INT| true)
    });
    let st = state.clone();
    engine.register_fn("param", move |name: &str, default: FLOAT| -> R<FLOAT> {
        typed_param(&st, name, default, "a finite number", |x: &FLOAT| {
            x.is_finite()
        })
    });
    let st = state.clone();
    engine.register_fn("param", move |name: &str, default: bool| -> R<bool> {
        typed_param(&st, name, default, "true or false", |_: &bool| true)
    });
    let st = state.clone();
    engine.register_fn(
        "param",
        move |name: &str, default: ImmutableString| -> R<ImmutableString> {
            Ok(take_param(&st, name).map_or(default, Into::into))
        },
    );

    // Planning.
    let st = state.clone();
    engine.register_fn("plan", move |s: &mut ScenarioBuilder| -> R<PlanResult> {
        plan_from_script(&st, s, None)
    });
    let st = state.clone();
    engine.register_fn(
        "plan",
        move |s: &mut ScenarioBuilder, seed: INT| -> R<PlanResult> {
            if seed < 0 {
                return Err(rt(format!("the seed must be ≥ 0, got {seed}")));
            }
            plan_from_script(&st, s, Some(seed as u64))
        },
    );
}

/// The script parameter `name` parsed as the type of `default` (the default when it was not
/// given), or an error naming what was expected.
fn typed_param<T: std::str::FromStr>(
    state: &Shared,
    name: &str,
    default: T,
    expected: &str,
    valid: impl Fn(&T) -> bool,
) -> R<T> {
    match take_param(state, name) {
        None => Ok(default),
        Some(v) => match v.trim().parse::<T>() {
            Ok(x) if valid(&x) => Ok(x),
            _ => Err(rt(format!(
                "parameter '{name}': expected {expected}, got '{v}'"
            ))),
        },
    }
}

fn take_param(state: &Shared, name: &str) -> Option<String> {
    let mut st = state.borrow_mut();
    st.asked.insert(name.to_string());
    st.params.get(name).cloned()
}

fn limit_error(message: String) -> Box<EvalAltResult> {
    EvalAltResult::ErrorTerminated(message.into(), rhai::Position::NONE).into()
}

/// The budget of a script's planner calls, checked before each call: at most `max_plans`
/// calls; the calls' time so far plus the longest call so far (the likely cost of the next one)
/// within `max_plan_seconds`; the run's time plus that within `max_seconds`.
fn check_plan_budget(st: &RunState) -> R<()> {
    let limits = &st.limits;
    if st.plans >= limits.max_plans {
        return Err(limit_error(format!(
            "the script called plan() {} times, the most a run may (limit max_plans)",
            limits.max_plans
        )));
    }
    let next = st.longest_plan_seconds;
    if st.plan_seconds + next > limits.max_plan_seconds {
        return Err(limit_error(format!(
            "the script's {} plan() calls took {:.2} s; another one (the longest took {:.2} s) \
             would pass the {} s the planner may take in one run (limit max_plan_seconds)",
            st.plans, st.plan_seconds, next, limits.max_plan_seconds
        )));
    }
    let elapsed = st.start.elapsed().as_secs_f64();
    if elapsed + next > limits.max_seconds {
        return Err(limit_error(format!(
            "the script ran {elapsed:.2} s; another plan() (the longest took {next:.2} s) would \
             pass its {} s (limit max_seconds)",
            limits.max_seconds
        )));
    }
    Ok(())
}

fn plan_from_script(state: &Shared, s: &mut ScenarioBuilder, seed: Option<u64>) -> R<PlanResult> {
    let path = {
        let st = state.borrow();
        check_plan_budget(&st)?;
        st.path.clone()
    };
    // The call's time includes building (and validating) the scenario, reading the robot file
    // among it; a call that fails (and a script may catch) counts as well.
    let start = Instant::now();
    let result = s
        .build(&path)
        .map_err(|e| {
            let line =
                e.at.line()
                    .map_or(String::new(), |l| format!(" (entry made at line {l})"));
            rt(format!("{}{line}", e.message))
        })
        .map(|scenario| {
            s.remember_vrps(&scenario);
            let options = PlanOptions {
                seed,
                solver: SolverKind::ActiveSet,
                ..PlanOptions::default()
            };
            PlanResult {
                outcome: plan(&scenario, &options, &mut |_| {}),
                vrps: scenario.vrps.iter().map(|v| [v.x, v.y, v.z]).collect(),
                vrp_auto: scenario.vrp_auto.clone(),
                static_margins: scenario.static_margins.clone(),
            }
        });
    let took = start.elapsed().as_secs_f64();
    let mut st = state.borrow_mut();
    st.plans += 1;
    st.plan_seconds += took;
    st.longest_plan_seconds = st.longest_plan_seconds.max(took);
    result
}

/// A planning model as a script map: `name`, `mass` (kg), `gravity` (m/s²), `dz_vrp` (m) and
/// `limbs`, a map from `foot_r` … `hand_l` to `joint_offset` (Vec3, m), `q_min`, `q_max` ([α, β]
/// rad, d m), `v_max` (Vec3, m/s), `mu`, `fz_min`, `fz_max` (N), `tau_z_max` (N·m), `cop_min`,
/// `cop_max` ([x, y], m).
fn robot_model_map(model: &mcdcm_robot::RobotModel) -> Map {
    let floats = |v: &[f64]| -> Dynamic {
        v.iter()
            .map(|x| Dynamic::from(*x))
            .collect::<Array>()
            .into()
    };
    let mut limbs = Map::new();
    for limb in mcdcm_robot::Limb::ALL {
        let p = model.limb(limb);
        let mut m = Map::new();
        m.insert("joint_offset".into(), Dynamic::from(Vec3(p.joint_offset)));
        m.insert("q_min".into(), floats(&p.q_min));
        m.insert("q_max".into(), floats(&p.q_max));
        m.insert("v_max".into(), Dynamic::from(Vec3(p.v_max)));
        m.insert("mu".into(), Dynamic::from(p.mu));
        m.insert("fz_min".into(), Dynamic::from(p.fz_min));
        m.insert("fz_max".into(), Dynamic::from(p.fz_max));
        m.insert("tau_z_max".into(), Dynamic::from(p.tau_z_max));
        m.insert("cop_min".into(), floats(&p.cop_min));
        m.insert("cop_max".into(), floats(&p.cop_max));
        limbs.insert(limb.name().into(), Dynamic::from(m));
    }
    let mut out = Map::new();
    out.insert("name".into(), Dynamic::from(model.name.clone()));
    out.insert("mass".into(), Dynamic::from(model.mass));
    out.insert("gravity".into(), Dynamic::from(model.gravity));
    out.insert("dz_vrp".into(), Dynamic::from(model.dz_vrp));
    out.insert("limbs".into(), Dynamic::from(limbs));
    out
}
