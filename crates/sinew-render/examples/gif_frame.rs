//! Extracts one frame of a GIF (composited as a viewer shows it) to a PNG, to look at animations.
//!
//! `cargo run -p sinew-render --example gif_frame -- IN.gif FRAME OUT.png`

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let [_, input, frame, output] = args.as_slice() else {
        eprintln!("usage: gif_frame IN.gif FRAME OUT.png");
        return ExitCode::from(2);
    };
    match extract(input, frame, output) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("gif_frame: {e}");
            ExitCode::FAILURE
        }
    }
}

fn extract(input: &str, frame: &str, output: &str) -> Result<(), Box<dyn std::error::Error>> {
    let wanted: usize = frame.parse()?;
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(std::fs::File::open(input)?)?;
    let (w, h) = (usize::from(decoder.width()), usize::from(decoder.height()));
    let mut canvas = vec![0u8; w * h * 4];
    let mut index = 0;
    while let Some(f) = decoder.read_next_frame()? {
        let (left, top) = (usize::from(f.left), usize::from(f.top));
        for y in 0..usize::from(f.height) {
            for x in 0..usize::from(f.width) {
                let src = (y * usize::from(f.width) + x) * 4;
                if f.buffer[src + 3] == 0 {
                    continue;
                }
                let dst = ((top + y) * w + left + x) * 4;
                canvas[dst..dst + 4].copy_from_slice(&f.buffer[src..src + 4]);
            }
        }
        if index == wanted {
            let file = std::io::BufWriter::new(std::fs::File::create(output)?);
            let mut encoder = png::Encoder::new(file, u32::try_from(w)?, u32::try_from(h)?);
            encoder.set_color(png::ColorType::Rgba);
            encoder.set_depth(png::BitDepth::Eight);
            encoder.write_header()?.write_image_data(&canvas)?;
            println!("frame {wanted} of {input} ({w}x{h}) -> {output}");
            return Ok(());
        }
        index += 1;
    }
    Err(format!("{input} has only {index} frames").into())
}
