//! `ppide`: real-time path planning among moving obstacles, from the command line. Everything
//! is in the library ([`ppide_cli`]), which the Python package shares.

fn main() -> std::process::ExitCode {
    ppide_cli::main()
}
