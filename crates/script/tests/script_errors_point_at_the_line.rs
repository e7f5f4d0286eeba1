//! A broken or runaway script fails cleanly and quickly (well under the limits' seconds), with
//! the file, line and column of the fault and the script's call stack; never a panic.

use std::path::{Path, PathBuf};
use std::time::Instant;

use mcdcm_script::{
    ErrorKind, Limits, Params, ScriptError, ScriptOptions, run_script, run_script_text,
};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mcdcm-script-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

struct Failed {
    kind: ErrorKind,
    file: PathBuf,
    line: Option<usize>,
    column: Option<usize>,
    message: String,
    stack: Vec<mcdcm_script::Frame>,
    text: String,
    seconds: f64,
}

fn fail(text: &str, path: &Path) -> Failed {
    let start = Instant::now();
    let err = run_script_text(text, path, &Params::new(), &ScriptOptions::default())
        .expect_err("the script should fail");
    let seconds = start.elapsed().as_secs_f64();
    let rendered = err.to_string();
    match err {
        ScriptError::Script {
            kind,
            file,
            line,
            column,
            message,
            stack,
        } => Failed {
            kind,
            file,
            line,
            column,
            message,
            stack,
            text: rendered,
            seconds,
        },
        other => panic!("expected a script error, got {other:?}"),
    }
}

#[test]
fn a_syntax_error_names_line_and_column() {
    let f = fail(
        "let s = scenario(\"x\");\nlet a = 1 +;\ns\n",
        Path::new("dir/broken.rhai"),
    );
    assert_eq!(f.kind, ErrorKind::Syntax);
    assert_eq!((f.line, f.column), (Some(2), Some(12)));
    assert_eq!(f.file, Path::new("dir/broken.rhai"));
    assert!(
        f.text.starts_with("dir/broken.rhai:2:12: syntax error"),
        "{}",
        f.text
    );
}

#[test]
fn a_type_error_names_the_operation() {
    let f = fail(
        "let s = scenario(\"x\");\nlet p = vec3(1, 2, 3);\nlet q = p + 1;\ns\n",
        Path::new("t.rhai"),
    );
    assert_eq!(f.kind, ErrorKind::Type);
    assert_eq!((f.line, f.column), (Some(3), Some(11)));
    assert!(f.message.contains("Vec3"), "{}", f.message);

    let f = fail("let v = vec3(\"one\", 2, 3);\n", Path::new("t.rhai"));
    assert_eq!(f.kind, ErrorKind::Type);
    assert_eq!((f.line, f.column), (Some(1), Some(9)));
    assert!(f.message.contains("a number for x"), "{}", f.message);

    // An angle must say its unit: a bare number is not an Angle.
    let f = fail("let o = rpy(0.0, deg(-90), deg(0));\n", Path::new("t.rhai"));
    assert_eq!(f.kind, ErrorKind::Type);
    assert_eq!(f.line, Some(1));
}

#[test]
fn an_infinite_loop_stops_at_the_operation_limit() {
    let f = fail(
        "let i = 0;\nloop {\n    i += 1;\n}\n",
        Path::new("spin.rhai"),
    );
    assert_eq!(f.kind, ErrorKind::Limit);
    assert!(f.message.contains("max_operations"), "{}", f.message);
    assert_eq!(f.line, Some(3));
    assert!(f.seconds < 10.0, "took {} s", f.seconds);
}

#[test]
fn a_huge_allocation_stops_at_the_size_limits() {
    let f = fail(
        "let a = [];\na.pad(1_000_000_000, 0);\n",
        Path::new("big.rhai"),
    );
    assert_eq!(f.kind, ErrorKind::Limit);
    assert_eq!((f.line, f.column), (Some(2), Some(3)));
    assert!(f.message.contains("array"), "{}", f.message);
    assert!(f.seconds < 2.0, "took {} s", f.seconds);

    let f = fail("let s = \"x\";\nloop { s += s; }\n", Path::new("big.rhai"));
    assert_eq!(f.kind, ErrorKind::Limit);
    assert_eq!(f.line, Some(2));
    assert!(f.message.contains("string"), "{}", f.message);
    assert!(f.seconds < 2.0, "took {} s", f.seconds);
}

#[test]
fn endless_recursion_stops_at_the_call_depth() {
    let f = fail("fn f(n) {\n    f(n + 1)\n}\nf(0)\n", Path::new("deep.rhai"));
    assert_eq!(f.kind, ErrorKind::Limit);
    assert!(f.message.contains("max_call_levels"), "{}", f.message);
    assert!(f.seconds < 2.0, "took {} s", f.seconds);
}

#[test]
fn an_error_in_a_function_carries_the_call_stack() {
    let text = "fn inner(s) {\n    s.contact(\"a\", \"tail\", vec3(0, 0, 0))\n}\n\
                fn outer(s) { inner(s) }\nlet s = scenario(\"x\");\nouter(s);\ns\n";
    let f = fail(text, Path::new("stack.rhai"));
    assert_eq!(f.kind, ErrorKind::Runtime);
    assert_eq!((f.line, f.column), (Some(2), Some(7)));
    assert!(f.message.contains("unknown limb 'tail'"), "{}", f.message);
    let frames: Vec<(&str, Option<usize>)> = f
        .stack
        .iter()
        .map(|fr| (fr.function.as_str(), fr.line))
        .collect();
    assert_eq!(
        frames,
        vec![("function 'inner'", Some(4)), ("function 'outer'", Some(6))]
    );
    assert!(
        f.text
            .contains("in function 'outer' called at stack.rhai:6:1"),
        "{}",
        f.text
    );
}

#[test]
fn imports_stay_in_the_script_folder() {
    let dir = scratch("imports");
    std::fs::write(
        dir.join("helper.rhai"),
        "// a helper\nfn bad(s) {\n    s.stance([\"nope\"], vec3(0, 0, 0.9));\n}\n",
    )
    .unwrap();
    let main = dir.join("main.rhai");
    std::fs::write(
        &main,
        "import \"helper\" as h;\nlet s = scenario(\"x\");\nh::bad(s);\ns\n",
    )
    .unwrap();
    let err = run_script(&main, &Params::new(), &ScriptOptions::default()).unwrap_err();
    let ScriptError::Script {
        kind,
        file,
        line,
        stack,
        ..
    } = &err
    else {
        panic!("{err:?}")
    };
    assert_eq!(*kind, ErrorKind::Runtime);
    assert_eq!(file, &dir.join("helper.rhai"), "{err}");
    assert_eq!(*line, Some(3));
    assert_eq!(stack.len(), 1);
    assert_eq!(stack[0].file, main);
    assert_eq!(stack[0].line, Some(3));

    for path in ["../helper", "/etc/passwd", "sub/helper", "helper.rhai"] {
        let f = fail(&format!("import \"{path}\" as p;\n"), &main);
        assert_eq!(f.kind, ErrorKind::Sandbox, "{path}: {}", f.text);
        assert_eq!(f.line, Some(1), "{path}");
    }
    let f = fail("let x = eval(\"1 + 1\");\n", &main);
    assert_eq!(f.kind, ErrorKind::Syntax, "{}", f.text);
}

#[test]
fn an_invalid_scenario_points_at_the_entry_that_made_it() {
    let robot = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/robots/toro.yaml");
    let dir = robot.parent().unwrap().parent().unwrap();
    let text = "let s = scenario(\"x\");\ns.robot(\"robots/toro.yaml\");\n\
                s.contact(\"r\", \"foot_r\", vec3(0, -0.113, 0));\n\
                s.contact(\"h\", \"hand_r\", vec3(3, -0.3, 1));\n\
                s.stance([\"r\"], vec3(0.03, -0.113, 0.9));\n\
                s.stance([\"r\", \"h\"], vec3(0, 0, 0.9));\ns\n";
    let f = fail(text, &dir.join("reach.rhai"));
    assert_eq!(f.kind, ErrorKind::Scenario);
    assert_eq!((f.line, f.column), (Some(6), Some(3)));
    assert!(f.message.contains("stances[1].contacts"), "{}", f.message);
    assert!(f.message.contains("cannot reach"), "{}", f.message);

    // The same error inside s.plan() is a runtime error at the plan() call.
    let text = text.replace("\ns\n", "\nlet p = s.plan();\ns\n");
    let f = fail(&text, &dir.join("reach.rhai"));
    assert_eq!(f.kind, ErrorKind::Runtime);
    assert_eq!(f.line, Some(7));
    assert!(f.message.contains("entry made at line 6"), "{}", f.message);
}

#[test]
fn a_script_must_end_with_its_scenario() {
    let f = fail("let s = scenario(\"x\");\n42\n\n", Path::new("r.rhai"));
    assert_eq!(f.kind, ErrorKind::Result);
    assert_eq!(f.line, Some(2));
    assert!(f.message.contains("i64"), "{}", f.message);
}

#[test]
fn parameters_are_typed_and_must_be_used() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/walk.rhai");
    let mut params = Params::new();
    params.insert("steps".into(), "six".into());
    let err = run_script(&path, &params, &ScriptOptions::default()).unwrap_err();
    assert_eq!(err.kind(), Some(ErrorKind::Runtime));
    assert!(err.to_string().contains("walk.rhai:9:"), "{err}");
    assert!(
        err.to_string().contains("expected an integer, got 'six'"),
        "{err}"
    );

    let mut params = Params::new();
    params.insert("stpes".into(), "6".into());
    let err = run_script(&path, &params, &ScriptOptions::default()).unwrap_err();
    assert!(
        matches!(&err, ScriptError::Param { name, message } if name == "stpes" && message.contains("steps")),
        "{err:?}"
    );
    assert!(mcdcm_script::parse_param("steps").is_err());
    assert!(mcdcm_script::parse_param("../x=1").is_err());
    assert_eq!(
        mcdcm_script::parse_param("steps=6").unwrap(),
        ("steps".to_string(), "6".to_string())
    );
}

#[test]
fn the_wall_clock_and_plan_limits_stop_a_script() {
    let options = ScriptOptions {
        limits: Limits {
            max_operations: u64::MAX,
            max_seconds: 0.2,
            ..Limits::default()
        },
        ..ScriptOptions::default()
    };
    let start = Instant::now();
    let err = run_script_text(
        "let i = 0;\nloop { i += 1; }\n",
        Path::new("clock.rhai"),
        &Params::new(),
        &options,
    )
    .unwrap_err();
    assert_eq!(err.kind(), Some(ErrorKind::Limit), "{err}");
    assert!(err.to_string().contains("max_seconds"), "{err}");
    assert!(err.to_string().starts_with("clock.rhai:2:"), "{err}");
    assert!(start.elapsed().as_secs_f64() < 5.0);

    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts");
    let options = ScriptOptions {
        limits: Limits {
            max_plans: 2,
            ..Limits::default()
        },
        ..ScriptOptions::default()
    };
    let text = "let s = scenario(\"x\");\ns.robot(\"../scenarios/robots/toro.yaml\");\n\
                s.contact(\"r\", \"foot_r\", vec3(0, -0.113, 0));\n\
                s.contact(\"l\", \"foot_l\", vec3(0, 0.113, 0));\n\
                s.stance([\"r\", \"l\"], vec3(0.03, 0, 0.9));\ns.durations([1.0]);\n\
                loop {\n    let p = s.plan();\n}\n";
    let err = run_script_text(text, &dir.join("plans.rhai"), &Params::new(), &options).unwrap_err();
    assert_eq!(err.kind(), Some(ErrorKind::Limit), "{err}");
    assert!(err.to_string().contains("max_plans"), "{err}");
    assert!(err.to_string().contains("plans.rhai:8:"), "{err}");
}

#[test]
fn the_robot_file_must_be_a_relative_yaml_path() {
    for path in ["/etc/passwd", "/tmp/robot.yaml", "robot.txt"] {
        let f = fail(
            &format!("let s = scenario(\"x\");\ns.robot(\"{path}\");\ns\n"),
            Path::new("r.rhai"),
        );
        assert_eq!(f.kind, ErrorKind::Runtime, "{path}");
        assert_eq!((f.line, f.column), (Some(2), Some(3)), "{path}");
    }
}
