//! Renders a creature and program with the library API (as the web server does) and reports the
//! time taken: `cargo run --release -p sinew-render --example render -- CREATURE PROG OUT.gif`.

use std::process::ExitCode;
use std::time::Instant;

use sinew_core::{Creature, Program};
use sinew_render::{RenderOptions, render_gif, render_png, render_svg};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let [_, creature, program, output] = args.as_slice() else {
        eprintln!("usage: render CREATURE.toml PROGRAM.json OUT.gif|png|svg");
        return ExitCode::from(2);
    };
    match run(creature, program, output) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("render: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(creature: &str, program: &str, output: &str) -> Result<(), Box<dyn std::error::Error>> {
    let creature = Creature::from_toml(&std::fs::read_to_string(creature)?)?;
    let program = Program::from_json(&std::fs::read_to_string(program)?)?;
    let options = RenderOptions::default();
    let started = Instant::now();
    let bytes = if output.ends_with(".gif") {
        render_gif(&creature, &program, &options)?
    } else if output.ends_with(".png") {
        render_png(&creature, &program, &options)?
    } else {
        render_svg(&creature, &program, &options)?.into_bytes()
    };
    let took = started.elapsed();
    std::fs::write(output, &bytes)?;
    println!(
        "{output}: {} bytes in {:.3} s",
        bytes.len(),
        took.as_secs_f64()
    );
    Ok(())
}
