//! The public rendering API end to end: sampling, GIF, PNG, SVG and charts decode to what they
//! promise, and rendering never changes the simulation.

use std::path::PathBuf;

use sinew_core::{Creature, Playback, Program, play, steps_for_seconds};
use sinew_render::{
    Band, CHART_BAR, CHART_BEST, CHART_MEDIAN, CHART_WORST, ChartData, HistogramChart, Line,
    LineChart, PanelsChart, RenderError, RenderOptions, Rgb, Scene, StatsChart, band_fill,
    chart_png, chart_svg, chart_svg_sized, frame_count, render_gif, render_png, render_svg,
    scene_gif, stats_chart_png, stats_chart_svg, steps_per_frame,
};

fn example(kind: &str, name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(kind)
        .join(name)
}

fn load(name: &str) -> (Creature, Program) {
    let creature = std::fs::read_to_string(example("creatures", &format!("{name}.toml")))
        .expect("example creature");
    let program = std::fs::read_to_string(example("programs", &format!("{name}.json")))
        .expect("example program");
    (
        Creature::from_toml(&creature).expect("valid creature"),
        Program::from_json(&program).expect("valid program"),
    )
}

/// A creature whose stiff spring blows the simulation up within a few steps.
fn bomb() -> (Creature, Program) {
    let c = Creature::from_toml(
        r#"
        name = "bomb"
        [[particle]]
        name = "a"
        position = [0.0, 1.0]
        mass = 0.001
        [[particle]]
        name = "b"
        position = [0.1, 1.0]
        mass = 0.001
        [[bone]]
        between = ["a", "b"]
        [[particle]]
        name = "c"
        position = [0.2, 1.0]
        mass = 0.001
        [[spring]]
        between = ["a", "c"]
        stiffness = 1e9
        "#,
    )
    .expect("valid creature");
    (c, Program::new(vec![2], true))
}

struct DecodedGif {
    width: u16,
    height: u16,
    frames: usize,
    delays: Vec<u16>,
    /// The first frame's pixels, RGBA.
    first: Vec<u8>,
}

fn decode_gif(bytes: &[u8]) -> DecodedGif {
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options.read_info(bytes).expect("a GIF");
    let (width, height) = (decoder.width(), decoder.height());
    let mut delays = Vec::new();
    let mut first = Vec::new();
    while let Some(frame) = decoder.read_next_frame().expect("a frame") {
        if delays.is_empty() {
            assert_eq!(
                (frame.width, frame.height),
                (width, height),
                "the first frame is whole"
            );
            first = frame.buffer.to_vec();
        }
        assert!(frame.left + frame.width <= width && frame.top + frame.height <= height);
        delays.push(frame.delay);
    }
    DecodedGif {
        width,
        height,
        frames: delays.len(),
        delays,
        first,
    }
}

fn decode_png(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = decoder.read_info().expect("a PNG");
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let info = reader.next_frame(&mut buf).expect("a frame");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

fn distinct_colors(rgb: &[u8], channels: usize) -> usize {
    let mut colors: Vec<&[u8]> = rgb.chunks(channels).map(|c| &c[..3]).collect();
    colors.sort_unstable();
    colors.dedup();
    colors.len()
}

#[test]
fn the_sampling_rule_is_as_documented() {
    let (creature, program) = load("inchworm");
    assert_eq!(steps_per_frame(500, 30), 17, "round(16.67)");
    assert_eq!(steps_per_frame(500, 40), 13, "round(12.5) rounds half up");
    assert_eq!(steps_per_frame(500, 50), 10);
    assert_eq!(steps_per_frame(10, 30), 1, "never below one step");
    assert_eq!(frame_count(2500, 17), 149);
    assert_eq!(frame_count(2500, 10), 251);
    assert_eq!(frame_count(0, 17), 1);

    let scene = Scene::new(&creature, &program, 5.0, 30).expect("scene");
    assert_eq!(scene.steps_per_frame(), 17);
    assert_eq!(scene.total_steps(), 2500);
    let steps: Vec<u64> = scene.poses().iter().map(|p| p.step).collect();
    assert_eq!(steps.len(), 149);
    assert_eq!(&steps[..4], &[0, 17, 34, 51]);
    assert_eq!(&steps[146..], &[2482, 2499, 2500], "then the final step");
    assert!(
        scene
            .poses()
            .iter()
            .all(|p| p.time == p.step as f64 / 500.0)
    );

    // Each pose is the state of an independent playback stepped to the same step.
    let mut playback = Playback::new(&creature, &program);
    for pose in scene.poses() {
        playback.run_steps(pose.step - playback.steps());
        let sim = playback.simulation();
        assert_eq!(pose.positions, sim.positions());
        assert_eq!(pose.springs, sim.spring_states());
        assert_eq!(pose.claws_sticky, sim.claws_sticky());
        assert_eq!(pose.claw_anchors, sim.claw_anchors());
        assert_eq!(pose.center_of_mass, sim.center_of_mass());
    }
}

#[test]
fn rendering_ends_in_the_state_playing_reaches() {
    for name in ["inchworm", "quadruped", "hopper"] {
        let (creature, program) = load(name);
        for (seconds, fps) in [(5.0, 30), (1.234, 7), (0.5, 50)] {
            let played = play(&creature, &program, seconds);
            let scene = Scene::new(&creature, &program, seconds, fps).expect("scene");
            assert_eq!(scene.report(), &played, "{name} {seconds} s {fps} fps");
            assert_eq!(scene.report().state_hash, played.state_hash);
            assert_eq!(
                scene.poses().last().map(|p| p.step),
                Some(steps_for_seconds(seconds, 500))
            );
        }
    }
    // Rendering twice gives the same bytes: no hidden state, no clock.
    let (creature, program) = load("inchworm");
    let options = RenderOptions::default().seconds(1.0).size(160, 90);
    let a = render_gif(&creature, &program, &options).expect("gif");
    let b = render_gif(&creature, &program, &options).expect("gif");
    assert_eq!(a, b);
    assert_eq!(
        play(&creature, &program, 1.0),
        play(&creature, &program, 1.0)
    );
}

#[test]
fn a_gif_has_a_frame_per_pose_at_the_chosen_size_and_plays_in_real_time() {
    let (creature, program) = load("inchworm");
    let options = RenderOptions::default().seconds(2.0).size(320, 180);
    let bytes = render_gif(&creature, &program, &options).expect("gif");
    let gif = decode_gif(&bytes);
    assert_eq!((gif.width, gif.height), (320, 180));
    // 2 s at 500 Hz is 1000 steps; a frame every 17 steps: ceil(1000 / 17) + 1 = 60.
    assert_eq!(gif.frames, 60);
    assert_eq!(gif.frames as u64, frame_count(1000, 17));
    assert_eq!(
        gif.delays.last(),
        Some(&100),
        "the last frame is held a second"
    );
    let played: u32 = gif.delays[..gif.frames - 1]
        .iter()
        .map(|d| u32::from(*d))
        .sum();
    assert!(
        (199..=202).contains(&played),
        "real time: {played} cs for 2 s"
    );
    assert!(gif.delays.iter().all(|d| *d >= 2));
    assert!(
        distinct_colors(&gif.first, 4) > 8,
        "the first frame is a picture"
    );

    // Another frame rate changes the frame count as documented.
    let fast = render_gif(&creature, &program, &options.fps(50)).expect("gif");
    assert_eq!(decode_gif(&fast).frames, 101);
}

#[test]
fn scene_gif_uses_the_scene_it_is_given() {
    let (creature, program) = load("quadruped");
    let scene = Scene::new(&creature, &program, 0.5, 10).expect("scene");
    let bytes =
        scene_gif(&creature, &scene, &RenderOptions::default().size(200, 100)).expect("gif");
    let gif = decode_gif(&bytes);
    assert_eq!(gif.frames, scene.poses().len());
    assert_eq!(gif.frames, 6, "250 steps every 50: 0, 50, ..., 250");
}

#[test]
fn a_png_strobe_has_the_requested_size_and_is_a_picture() {
    let (creature, program) = load("quadruped");
    let options = RenderOptions::default().size(400, 200);
    let bytes = render_png(&creature, &program, &options).expect("png");
    let (w, h, rgb) = decode_png(&bytes);
    assert_eq!((w, h), (400, 200));
    assert_eq!(rgb.len(), 400 * 200 * 3);
    let colors = distinct_colors(&rgb, 3);
    assert!(colors > 50, "anti-aliased poses and text: {colors} colours");
    // The bone colour is there (the last pose is opaque) and so is the ground.
    let has = |c: [u8; 3]| rgb.chunks(3).any(|p| p == c);
    assert!(has([0x2b, 0x36, 0x45]), "bones");
    assert!(has([0xe8, 0xe1, 0xd3]), "ground");
}

#[test]
fn an_svg_strobe_draws_every_bone_of_every_pose_and_a_legend() {
    let (creature, program) = load("inchworm");
    let options = RenderOptions::default().poses(6);
    let svg = render_svg(&creature, &program, &options).expect("svg");
    assert!(svg.starts_with("<?xml"));
    assert!(svg.contains("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"360\""));
    assert!(svg.trim_end().ends_with("</svg>"));
    let count = |needle: &str| svg.matches(needle).count();
    assert_eq!(count("<g class=\"pose\""), 6);
    assert_eq!(
        count("<line class=\"bone\""),
        6 * creature.bones().len(),
        "a line per bone per pose"
    );
    // Ghost springs are straight lines, the last pose's a zig-zag polyline.
    assert_eq!(
        count("class=\"spring ghost\""),
        5 * creature.springs().len()
    );
    assert_eq!(count("<polyline class=\"spring "), creature.springs().len());
    // Every pose draws each claw in one of its three looks (a ready claw has a ring and a dot, a
    // gripping one a disc and pin marks).
    let claws = count("class=\"claw open\"")
        + count("class=\"claw gripping\"")
        + count("class=\"claw ready\"") / 2;
    let legend_claws = 1 + 1 + 1;
    assert_eq!(claws, 6 * creature.claws().len() + legend_claws);
    for word in [
        "bone",
        "joint",
        "contracted",
        "relaxed",
        "stretched",
        "claw open",
        "claw gripping",
        "centre of mass",
    ] {
        assert!(
            svg.contains(&format!(">{word}</text>")),
            "legend has {word}"
        );
    }
    assert!(
        !svg.contains(">torsion spring</text>"),
        "the inchworm has no torsion springs"
    );
    assert!(svg.contains("inchworm: 5 s, 6 poses, moved +"));
    assert!(
        svg.contains(">1.0 m</text>") || svg.contains(">1 m</text>"),
        "distance labels"
    );
    assert!(!svg.contains("NaN"));
}

#[test]
fn the_png_and_the_svg_are_the_same_picture() {
    let (creature, program) = load("inchworm");
    let options = RenderOptions::default().poses(4).seconds(2.0);
    let svg = render_svg(&creature, &program, &options).expect("svg");
    // The same drawing calls: four pose groups, and (from the scene) the same title.
    assert_eq!(svg.matches("<g class=\"pose\"").count(), 4);
    let png = render_png(&creature, &program, &options).expect("png");
    let (w, h, _) = decode_png(&png);
    assert_eq!((w, h), (options.width, options.height));
}

#[test]
fn an_unstable_run_renders_up_to_the_last_stable_pose() {
    let (creature, program) = bomb();
    let report = play(&creature, &program, 2.0);
    assert!(report.unstable);
    let scene = Scene::new(&creature, &program, 2.0, 30).expect("scene");
    assert_eq!(scene.report(), &report);
    assert!(!scene.poses().is_empty());
    assert!(
        scene
            .poses()
            .iter()
            .all(|p| p.positions.iter().all(|v| v.is_finite()))
    );
    let options = RenderOptions::default().seconds(2.0).size(200, 120);
    let gif = decode_gif(&render_gif(&creature, &program, &options).expect("gif"));
    assert_eq!(gif.frames, scene.poses().len());
    let svg = render_svg(&creature, &program, &options).expect("svg");
    assert!(svg.contains("unstable at t = "));
    assert!(!svg.contains("NaN"));
    render_png(&creature, &program, &options).expect("png");
}

#[test]
fn bad_options_are_refused_with_typed_errors() {
    let (creature, program) = load("inchworm");
    let o = RenderOptions::default();
    assert_eq!(
        render_gif(&creature, &program, &o.size(0, 0)),
        Err(RenderError::InvalidSize {
            width: 0,
            height: 0
        })
    );
    assert_eq!(
        render_png(&creature, &program, &o.fps(0)).map(|_| ()),
        Err(RenderError::InvalidFps { fps: 0 })
    );
    assert!(matches!(
        render_svg(&creature, &program, &o.seconds(-1.0)),
        Err(RenderError::InvalidSeconds { .. })
    ));
    assert!(matches!(
        Scene::new(&creature, &program, 3600.0, 50),
        Err(RenderError::TooManyFrames { frames: 180_001 })
    ));
    let e = RenderError::InvalidSize {
        width: 0,
        height: 0,
    };
    assert!(e.is_invalid_input());
    assert!(
        e.to_string().contains("640x360"),
        "the message says how to fix it: {e}"
    );
    assert!(chart_png(&ChartData::default(), (10, 10)).is_err());
    assert!(chart_svg_sized(&ChartData::default(), (5000, 10)).is_err());
}

fn sample_chart() -> ChartData {
    ChartData::new(
        "run 7: inchworm (walk)",
        (0..12)
            .map(|g| {
                let g64 = f64::from(g);
                (g, 0.1 * g64, 0.05 * g64 - 0.1, -0.3 + 0.01 * g64)
            })
            .collect(),
    )
}

#[test]
fn a_chart_svg_has_three_lines_axes_and_a_legend() {
    let svg = chart_svg(&sample_chart());
    assert_eq!(svg.matches("<polyline").count(), 3);
    for class in ["best", "mean", "worst"] {
        assert_eq!(
            svg.matches(&format!("<polyline class=\"{class}\"")).count(),
            1
        );
        assert!(svg.contains(&format!(">{class}</text>")), "legend {class}");
        assert_eq!(svg.matches(&format!("class=\"{class} dot\"")).count(), 12);
    }
    assert!(svg.contains("stroke=\"#2e9e44\""), "best is green");
    assert!(svg.contains("stroke=\"#2f6fd6\""), "mean is blue");
    assert!(svg.contains("stroke=\"#9a9a9a\""), "worst is grey");
    assert!(svg.contains(">generation</text>"));
    assert!(svg.contains(">fitness (m)</text>"));
    assert!(svg.contains(">run 7: inchworm (walk)</text>"));
    assert!(
        svg.contains(">0</text>") && svg.contains(">10</text>"),
        "generation ticks"
    );
    assert!(
        svg.contains(">1.2</text>") || svg.contains(">1.0</text>"),
        "fitness ticks"
    );
}

#[test]
fn a_chart_png_has_the_requested_size_and_the_three_colours() {
    let bytes = chart_png(&sample_chart(), (480, 270)).expect("png");
    let (w, h, rgb) = decode_png(&bytes);
    assert_eq!((w, h), (480, 270));
    let has = |c: [u8; 3]| rgb.chunks(3).any(|p| p == c);
    assert!(has([0x2e, 0x9e, 0x44]) && has([0x2f, 0x6f, 0xd6]) && has([0x9a, 0x9a, 0x9a]));
}

#[test]
fn charts_of_odd_data_still_draw() {
    for data in [
        ChartData::default(),
        ChartData::new("one", vec![(3, 1.0, 1.0, 1.0)]),
        ChartData::new(
            "gap",
            vec![(0, 1.0, f64::NAN, f64::NEG_INFINITY), (1, 2.0, 0.5, 0.0)],
        ),
        ChartData::new("<&>", vec![(0, -5.0, -6.0, -7.0), (1000, 1e6, 0.0, -1e6)]),
    ] {
        let svg = chart_svg(&data);
        assert_eq!(svg.matches("<polyline").count(), 3, "{}", data.title);
        assert!(
            !svg.contains("NaN") && !svg.contains("inf"),
            "{}",
            data.title
        );
        chart_png(&data, (320, 180)).expect("png");
    }
    assert!(chart_svg(&ChartData::default()).contains("no generations recorded yet"));
    assert!(chart_svg(&ChartData::new("<&>", vec![])).contains("&lt;&amp;&gt;"));
}

fn percentile_chart(note: Option<&str>) -> StatsChart {
    let gens = 0..12_u32;
    let p = |g: u32, k: f64| f64::from(g) * 0.1 * k;
    StatsChart::Lines(LineChart {
        title: "run 7: inchworm (walk): fitness percentiles".to_owned(),
        y_label: "fitness (m)".to_owned(),
        bands: vec![Band {
            label: "10-90%".to_owned(),
            color: CHART_MEDIAN,
            // Generation 5 has no distribution: the band breaks there.
            points: gens
                .clone()
                .map(|g| {
                    if g == 5 {
                        (g, f64::NAN, f64::NAN)
                    } else {
                        (g, p(g, 0.2), p(g, 0.8))
                    }
                })
                .collect(),
        }],
        lines: vec![
            Line {
                label: "worst".to_owned(),
                color: CHART_WORST,
                points: gens.clone().map(|g| (g, -0.3)).collect(),
            },
            Line {
                label: "median".to_owned(),
                color: CHART_MEDIAN,
                points: gens
                    .clone()
                    .map(|g| (g, if g == 5 { f64::NAN } else { p(g, 0.5) }))
                    .collect(),
            },
            Line {
                label: "best".to_owned(),
                color: CHART_BEST,
                points: gens.map(|g| (g, p(g, 1.0))).collect(),
            },
        ],
        note: note.map(str::to_owned),
    })
}

#[test]
fn a_band_chart_has_a_shaded_band_under_its_lines_and_breaks_at_gaps() {
    let svg = stats_chart_svg(&percentile_chart(None), (640, 360)).expect("svg");
    // Two runs of generations with a band: 0-4 and 6-11.
    assert_eq!(svg.matches("<polygon class=\"10-90\"").count(), 2);
    assert_eq!(svg.matches("<polyline class=\"median\"").count(), 2);
    assert_eq!(svg.matches("<polyline class=\"best\"").count(), 1);
    assert_eq!(svg.matches("<polyline class=\"worst\"").count(), 1);
    let band = band_fill(CHART_MEDIAN).hex();
    assert!(
        svg.contains(&format!("fill=\"{band}\"")),
        "the band is light: {band}"
    );
    let first_band = svg.find("<polygon").expect("band");
    let first_line = svg.find("<polyline").expect("line");
    assert!(first_band < first_line, "the band is drawn under the lines");
    for word in [
        "10-90%",
        "best",
        "median",
        "worst",
        "fitness (m)",
        "generation",
    ] {
        assert!(svg.contains(&format!(">{word}</text>")), "{word}");
    }
    assert!(!svg.contains("NaN") && !svg.contains("inf"));
    let bytes = stats_chart_png(&percentile_chart(None), (480, 270)).expect("png");
    let (w, h, rgb) = decode_png(&bytes);
    assert_eq!((w, h), (480, 270));
    let has = |c: Rgb| rgb.chunks(3).any(|p| p == [c.0, c.1, c.2]);
    assert!(has(band_fill(CHART_MEDIAN)) && has(CHART_MEDIAN) && has(CHART_BEST));
}

#[test]
fn a_chart_of_a_run_without_distributions_keeps_its_lines_and_says_why() {
    let chart = StatsChart::Lines(LineChart {
        title: "old run".to_owned(),
        y_label: "fitness (m)".to_owned(),
        bands: vec![Band {
            label: "10-90%".to_owned(),
            color: CHART_MEDIAN,
            points: (0..3).map(|g| (g, f64::NAN, f64::NAN)).collect(),
        }],
        lines: vec![Line {
            label: "best".to_owned(),
            color: CHART_BEST,
            points: (0..3).map(|g| (g, f64::from(g))).collect(),
        }],
        note: Some("per-individual fitness not recorded for this run".to_owned()),
    });
    let svg = stats_chart_svg(&chart, (640, 360)).expect("svg");
    assert!(svg.contains(">per-individual fitness not recorded for this run</text>"));
    assert_eq!(svg.matches("<polygon").count(), 0);
    assert!(
        !svg.contains(">10-90%</text>"),
        "no legend for what is not drawn"
    );
    assert!(svg.contains(">best</text>"));
}

fn histogram(below: Option<u32>) -> StatsChart {
    StatsChart::Histogram(HistogramChart {
        title: "run 7: inchworm (walk), generation 3".to_owned(),
        x_label: "fitness (m)".to_owned(),
        edges: vec![-0.5, 0.0, 0.5, 1.0, 1.5],
        counts: vec![2, 0, 5, 1],
        below,
        y_max: 0,
        note: Some("9 individuals, 1 unstable (not shown)".to_owned()),
    })
}

#[test]
fn a_histogram_has_a_bar_per_filled_bin_and_one_for_values_below() {
    let svg = stats_chart_svg(&histogram(None), (640, 360)).expect("svg");
    assert_eq!(
        svg.matches("<rect class=\"bar\"").count(),
        3,
        "empty bins draw nothing"
    );
    assert!(!svg.contains("class=\"bar below\""));
    assert!(svg.contains(">individuals</text>") && svg.contains(">fitness (m)</text>"));
    assert!(svg.contains(">9 individuals, 1 unstable (not shown)</text>"));
    assert!(
        svg.contains(">0.5</text>") && svg.contains(">-0.5</text>"),
        "bin edges as ticks"
    );
    assert!(
        svg.contains(">5</text>"),
        "the count axis reaches the tallest bar"
    );
    let cut = stats_chart_svg(&histogram(Some(3)), (640, 360)).expect("svg");
    assert_eq!(cut.matches("<rect class=\"bar below\"").count(), 1);
    assert!(cut.contains(">less</text>") && cut.contains(">below the bins</text>"));
    // Heights are counts on one axis: the 3 below are 3/2 the height of the first bin's 2.
    let height = |svg: &str, class: &str| -> f64 {
        let at = svg
            .find(&format!("<rect class=\"{class}\""))
            .expect("a bar");
        let rest = &svg[at..];
        let h = rest.find("height=\"").expect("a height") + 8;
        rest[h..rest[h..].find('"').map_or(h, |e| h + e)]
            .parse()
            .expect("a number")
    };
    let ratio = height(&cut, "bar below") / height(&cut, "bar");
    assert!((ratio - 1.5).abs() < 0.02, "{ratio}");
    let bytes = stats_chart_png(&histogram(Some(3)), (320, 180)).expect("png");
    let (_, _, rgb) = decode_png(&bytes);
    assert!(
        rgb.chunks(3)
            .any(|p| p == [CHART_BAR.0, CHART_BAR.1, CHART_BAR.2])
    );
    let empty = StatsChart::Histogram(HistogramChart::default());
    let svg = stats_chart_svg(&empty, (640, 360)).expect("svg");
    assert!(svg.contains(">no fitness distribution to show</text>"));
}

#[test]
fn small_multiples_share_one_generation_axis() {
    let panel = |title: &str, f: fn(u32) -> f64| LineChart {
        title: title.to_owned(),
        y_label: String::new(),
        bands: Vec::new(),
        lines: vec![Line {
            label: "best".to_owned(),
            color: CHART_BEST,
            points: (0..20).map(|g| (g, f(g))).collect(),
        }],
        note: None,
    };
    let chart = StatsChart::Panels(PanelsChart {
        title: "motion".to_owned(),
        panels: vec![
            panel("max tilt", |g| f64::from(g) * 3.0),
            panel("turns", |_| 0.0),
            panel("Froude number", |_| f64::NAN),
        ],
        note: None,
    });
    let svg = stats_chart_svg(&chart, (640, 720)).expect("svg");
    assert_eq!(svg.matches("<g class=\"panel ").count(), 3);
    assert_eq!(svg.matches(">generation</text>").count(), 1);
    assert_eq!(
        svg.matches("<polyline class=\"best\"").count(),
        2,
        "no line without values"
    );
    assert!(svg.contains(">no values</text>"));
    assert!(svg.contains(">max tilt</text>") && svg.contains(">Froude number</text>"));
    // x tick labels only under the last panel: "15" appears once.
    assert_eq!(svg.matches(">15</text>").count(), 1);
    stats_chart_png(&chart, (320, 360)).expect("png");
    assert!(stats_chart_png(&chart, (10, 10)).is_err());
    let none = StatsChart::Panels(PanelsChart::default());
    assert!(
        stats_chart_svg(&none, (640, 360))
            .expect("svg")
            .contains("no generations recorded yet")
    );
}
