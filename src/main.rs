//! The `usar` binary: every command is in the library ([`usar::cli`]), so that a crate of
//! its own strategies builds the same binary with `usar::cli::main_with`.

fn main() -> std::process::ExitCode {
    usar::cli::main()
}
