//! `parse_param_list`, the FMUs' `scriptParams`: `name=value` entries separated by `;`, empty
//! entries and spaces ignored; a malformed entry or a name given twice is an error naming the
//! entry by its position.

use mcdcm_script::parse_param_list;

#[test]
fn param_lists_parse_and_name_their_bad_entries() {
    let p = parse_param_list(" steps = 4 ;; robot=../scenarios/robots/g1_model.yaml; ").unwrap();
    assert_eq!(p.len(), 2);
    assert_eq!(p["steps"], "4");
    assert_eq!(p["robot"], "../scenarios/robots/g1_model.yaml");
    assert!(parse_param_list("").unwrap().is_empty());
    let e = parse_param_list("a=1;b").unwrap_err();
    assert!(e.contains("entry 2 'b'") && e.contains("NAME=VALUE"), "{e}");
    let e = parse_param_list("a=1; a=2").unwrap_err();
    assert!(
        e.contains("entry 2") && e.contains("'a' given twice"),
        "{e}"
    );
    let e = parse_param_list("bad-name=1").unwrap_err();
    assert!(e.contains("entry 1"), "{e}");
}
