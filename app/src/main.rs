//! `lookdev`: the editor (no subcommand) and the command line (render, bench, views).

use clap::Parser;
use lookdev::cli::{self, Cli, Command};

fn main() {
    lookdev_renderer::gpu::keep_freed_memory();
    let args = Cli::parse();
    if args.verbose {
        // SAFETY: set before any other thread starts (the GPU and the editor come later).
        unsafe { std::env::set_var("LOOKDEV_VERBOSE", "1") };
    }
    let result = match &args.command {
        Some(Command::Render(render)) => cli::render(render),
        Some(Command::Bench(bench)) if bench.sweep_redraw.is_some() => {
            let csv = bench.sweep_redraw.as_deref().unwrap();
            let title = format!(
                "game arena, {} props, median GPU frame (from {})",
                bench.scene.props.unwrap_or(300),
                csv.display()
            );
            lookdev::cli::sweep::redraw(csv, &title).map(|table| print!("{table}"))
        }
        Some(Command::Bench(bench)) => match &bench.sweep {
            Some(counts) => lookdev::cli::sweep::sweep(bench, &counts.0).map(|(_, table)| print!("{table}")),
            None if bench.lights_pair.is_some() => {
                let counts = bench.lights_pair.unwrap_or_default();
                cli::lights_pair::lights_pair(bench, counts)
                    .map(|pair| print!("{}", cli::lights_pair::format_pair(&pair)))
            }
            None if bench.tiers => cli::bench_tiers(bench).map(|table| print!("{table}")),
            None if bench.env_cost => cli::bench_environment(bench).map(|table| print!("{table}")),
            None if bench.lut_cost => cli::bench_creative_lut(bench).map(|table| print!("{table}")),
            None if bench.throughput.is_some() => {
                let shot = bench.throughput.as_deref().unwrap_or(std::path::Path::new(""));
                cli::bench_throughput(bench, shot).map(|table| print!("{table}"))
            }
            None if bench.interactive => cli::bench_interactive(bench).map(|table| print!("{table}")),
            None if bench.view == cli::ALL_VIEWS => cli::bench_views(bench).map(|table| print!("{table}")),
            None => cli::bench(bench).map(|report| print!("{}", cli::format_report(&report))),
        },
        Some(Command::Cameras(args)) => cli::cameras(args).map(|text| print!("{text}")),
        Some(Command::Views) => {
            print!("{}", cli::views());
            Ok(())
        }
        Some(Command::Params(params)) => {
            if params.markdown {
                print!("{}", lookdev_renderer::settings::parameters_markdown());
            } else {
                print!("{}", lookdev_renderer::settings::parameters_table());
            }
            Ok(())
        }
        Some(Command::Diff(diff)) => match cli::diff(diff) {
            Ok((text, differ)) => {
                print!("{text}");
                std::process::exit(i32::from(differ));
            }
            Err(e) => Err(e),
        },
        Some(Command::Export(export)) => lookdev::export::export_command(export),
        Some(Command::Farm(farm)) => cli::farm::farm(farm).map(|text| print!("{text}")),
        Some(Command::LookAt(args)) => cli::look_at::look_at(args),
        Some(Command::Hdri(args)) => cli::hdri::write_hdri(args).map(|text| print!("{text}")),
        Some(Command::Turntable(turntable)) => cli::turntable::turntable(turntable).map(|text| print!("{text}")),
        Some(Command::ImportShot(import)) => {
            lookdev::import_shot::import_shot_command(import).map(|line| print!("{line}"))
        }
        None => lookdev::editor::run(
            args.file.as_deref(),
            args.look.as_deref(),
            args.compare.as_deref(),
            args.volumes.as_deref(),
        ),
    };
    if let Err(error) = result {
        eprintln!("lookdev: {error:#}");
        // 1 is `diff`'s "they differ"; errors exit 2 there, 1 everywhere else as before.
        let code = if matches!(args.command, Some(Command::Diff(_))) { 2 } else { 1 };
        std::process::exit(code);
    }
}
