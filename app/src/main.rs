//! `lookdev`: the editor (no subcommand) and the command line (render, bench, views).

use clap::Parser;
use lookdev::cli::{self, Cli, Command};

fn main() {
    let args = Cli::parse();
    let result = match &args.command {
        Some(Command::Render(render)) => cli::render(render),
        Some(Command::Bench(bench)) => cli::bench(bench).map(|report| print!("{}", cli::format_report(&report))),
        Some(Command::Views) => {
            print!("{}", cli::views());
            Ok(())
        }
        None => lookdev::editor::run(args.file.as_deref(), args.look.as_deref()),
    };
    if let Err(error) = result {
        eprintln!("lookdev: {error:#}");
        std::process::exit(1);
    }
}
