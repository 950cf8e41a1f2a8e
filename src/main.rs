//! `diarc`: the command line (the logic lives in `diarc_sim::cli`).

fn main() -> std::process::ExitCode {
    std::process::ExitCode::from(diarc_sim::cli::main(std::env::args_os()))
}
