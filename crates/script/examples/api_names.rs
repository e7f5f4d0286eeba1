//! Prints the registered script API (a development aid).
#[allow(clippy::print_stdout)]
fn main() {
    for n in mcdcm_script::api_names() {
        println!("{n}");
    }
}
