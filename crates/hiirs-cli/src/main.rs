//! `hiirs`: the command line. A thin binary over the `hiirs` library crate.

fn main() {
    std::process::exit(hiirs::run(std::env::args_os()));
}
