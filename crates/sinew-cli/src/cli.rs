//! Command-line arguments (clap derive). Help texts here are the user's first documentation.

use std::path::PathBuf;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use sinew_evolve::SettingsOptions;

/// sinew animates any creature by evolution: a body of particles, bones,
/// joints, springs and claws learns to move through an evolved program of
/// op-codes, simulated bit-identically on every run and every machine.
#[derive(Debug, Parser)]
#[command(name = "sinew", version, propagate_version = true)]
#[command(after_help = "Examples:
  sinew evolve examples/creatures/inchworm.toml -o best.json
  sinew run examples/creatures/inchworm.toml --program best.json
  sinew render examples/creatures/inchworm.toml --program best.json -o walk.gif
  sinew export --run 1 --cycle -o walk-cycle.glb
  sinew runs list
  sinew check examples/creatures/inchworm.toml
  sinew program random examples/creatures/inchworm.toml --length 12 --seed 7
  sinew creature random --seed 7 --kind legged -o random.toml

Docs: docs/creature-format.md, docs/programs.md, docs/physics.md, docs/evolution.md,
docs/rendering.md, docs/export.md, docs/web.md, docs/python.md, docs/embedding.md, BENCHMARKS.md.
Exit codes: 0 success, 1 failure, 2 bad input, 130 interrupted by Ctrl-C.")]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

impl Cli {
    /// The command line: clap's, with what its derive cannot say from the
    /// one list of options ([`SettingsOptions::LIST`]): `evolve --resume`
    /// conflicts with the creature, the config, the terrains and every
    /// option but those it takes ([`sinew_evolve::OptionSpec::resume_takes`]).
    #[must_use]
    pub fn command_line() -> clap::Command {
        let conflicts: Vec<&'static str> = ["creature", "config", "terrain"]
            .into_iter()
            .chain(
                SettingsOptions::LIST
                    .iter()
                    .filter(|o| !o.resume_takes())
                    .map(|o| o.name),
            )
            .collect();
        <Self as CommandFactory>::command().mut_subcommand("evolve", |evolve| {
            evolve.mut_arg("resume", |resume| resume.conflicts_with_all(conflicts))
        })
    }

    /// Parses `argv` (program name first) with [`Cli::command_line`].
    ///
    /// # Errors
    /// clap's error for a usage error, `--help` or `--version`.
    pub fn parse_argv<I, T>(argv: I) -> Result<Self, clap::Error>
    where
        I: IntoIterator<Item = T>,
        T: Into<std::ffi::OsString> + Clone,
    {
        let mut matches = Self::command_line().try_get_matches_from(argv)?;
        Self::from_arg_matches_mut(&mut matches)
    }
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate a creature file and summarise it (parts, op-codes).
    #[command(after_help = "Example:\n  sinew check examples/creatures/inchworm.toml --json")]
    #[command(display_order = 8)]
    Check {
        /// The creature file (TOML); see docs/creature-format.md.
        creature: PathBuf,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Play a program on a creature and report how far it moved.
    #[command(
        after_help = "Example:\n  sinew run examples/creatures/inchworm.toml --program examples/programs/inchworm.json --seconds 10"
    )]
    #[command(display_order = 6)]
    Run {
        /// The creature file (TOML).
        creature: PathBuf,
        /// The program file (JSON): {"opcodes": [...], "loop": true}.
        #[arg(long, short = 'p')]
        program: PathBuf,
        /// Simulated time to play, in seconds (0 < S <= 1000000).
        #[arg(
            long,
            short = 's',
            default_value_t = 5.0,
            allow_negative_numbers = true
        )]
        seconds: f64,
        /// Play on this ground instead of the creature's own: a terrain file
        /// of [[terrain]] tables (docs/terrain.md), or `flat`.
        #[arg(long, value_name = "FILE.toml|flat")]
        terrain: Option<String>,
        /// Score the run as this task would (walk, jump or climb): applies the
        /// task's upright gate and prints its fitness.
        #[arg(long, value_parser = ["walk", "jump", "climb"])]
        task: Option<String>,
        /// The task's scoring (with --task).
        #[command(flatten)]
        scoring: ScoringArgs,
        /// Print one JSON object instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Write particle positions over time to a CSV file (t,particle,x,y).
    #[command(
        after_help = "Example:\n  sinew trace examples/creatures/inchworm.toml --program examples/programs/inchworm.json --every 10 -o trace.csv"
    )]
    #[command(display_order = 7)]
    Trace {
        /// The creature file (TOML).
        creature: PathBuf,
        /// The program file (JSON).
        #[arg(long, short = 'p')]
        program: PathBuf,
        /// Simulated time to play, in seconds.
        #[arg(
            long,
            short = 's',
            default_value_t = 5.0,
            allow_negative_numbers = true
        )]
        seconds: f64,
        /// Write a row every N physics steps (1 = every step). The start (t = 0) is always written.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..))]
        every: u64,
        /// Play on this ground instead of the creature's own: a terrain file
        /// of [[terrain]] tables (docs/terrain.md), or `flat`.
        #[arg(long, value_name = "FILE.toml|flat")]
        terrain: Option<String>,
        /// The CSV file to write.
        #[arg(long, short = 'o')]
        output: PathBuf,
    },
    /// Make or explain programs.
    #[command(subcommand)]
    #[command(display_order = 9)]
    Program(ProgramCommand),
    /// Make creatures: a random, plausible body that stands at rest.
    #[command(subcommand)]
    #[command(display_order = 9)]
    Creature(CreatureCommand),
    /// Evolve a program for a creature with a genetic algorithm (the main job).
    #[command(after_help = "Examples:
  sinew evolve examples/creatures/inchworm.toml -o best.json
  sinew evolve examples/creatures/hopper.toml --task jump --generations 30 --seed 7
  sinew evolve --config my-run.toml examples/creatures/quadruped.toml --threads 2
  sinew evolve --resume 3            # continue run 3 after a crash or Ctrl-C
  sinew evolve examples/creatures/star.toml --max-tilt off     # a wheel may turn over
  sinew evolve examples/creatures/biped.toml --target-speed 0.2 --max-tilt 30   # a stately stroll
  # every program on two grounds, the flat floor and rough ground (docs/terrain.md):
  sinew evolve examples/creatures/biped.toml --terrain flat --terrain examples/terrains/rough.toml

By default a walk must stay upright (60°), walk rather than run (Froude 0.5)
and not waste effort (0.1); the end of the run prints how the best program
moved (tilt, turns, airborne share, Froude number, cost of transport). Look
at it with `sinew render --run ID -o walk.png`. See docs/evolution.md,
section Believable gaits.

Every generation is committed to the run store (./sinew.db by default) with a
checkpoint, so Ctrl-C or a crash loses at most the generation in flight, and
--resume finishes the run exactly as if it had never stopped. The result does
not depend on --threads. See docs/evolution.md for every setting.")]
    #[command(display_order = 1)]
    Evolve(Box<EvolveArgs>),
    /// Evolve a repertoire: the best walk of each speed (MAP-Elites), a family of gaits for a blend space.
    #[command(after_help = "Examples:
  sinew repertoire examples/creatures/quadruped.toml -o quadruped-gaits.json
  sinew repertoire examples/creatures/biped.toml --speed-cells 8 --style height --style-cells 3

A repertoire run plays programs as `sinew evolve` does (the same task,
scoring and flags) but keeps the best walk of each cell of a grid over the
steady speed, a Froude speed v / sqrt(g h0) (h0: the starting height of the
centre of mass) from 0 to the square root of the Froude limit, and
optionally a style (height: the mean height of the centre of mass over its
starting height; airborne: the share of steps off the ground). Generation 0
is random; every later one is --population mutants of elites drawn from the
filled cells, each 1 to 3 edits that keep the timing of the rest of the
program. At the end every elite is played for 20 s and the table shows how
it moves and whether it keeps its pace (keep: the pace after 5 s over the
pace before). -o writes every cell, its program and its measures as JSON.

Not yet stored in the run store: a repertoire lives in the file -o writes.
See docs/repertoire.md.")]
    #[command(display_order = 1)]
    Repertoire(Box<RepertoireArgs>),
    /// List, show and export the runs in a run store.
    #[command(subcommand)]
    #[command(display_order = 2)]
    Runs(RunsCommand),
    /// Serve the local web app: runs, live fitness charts, replays and creatures in a browser.
    #[command(after_help = "Examples:
  sinew serve                          # http://127.0.0.1:7878, runs of ./sinew.db
  sinew serve --store runs.db --port 8080
  sinew serve --port 0                 # any free port; the URL is printed at start

  sinew serve --allow-edit --creatures my-creatures
                                       # the workshop: edit creatures, evolve them

Open the printed URL in a browser. Runs in progress update live while another
`sinew evolve` writes to the same store. Without --allow-edit the server only
reads: the editor (/editor) checks and previews creatures and downloads them,
but nothing is saved and no run starts. With --allow-edit the browser may save
creature files into the --creatures folder (created if missing) and start,
stop and resume evolutions into the store, each exactly as `sinew evolve`.
The server listens on 127.0.0.1 (this machine only) unless --host says otherwise;
there is no password, so a --host other than loopback shows your runs to anyone
who can reach the machine (and --allow-edit with it lets them write). Stop
with Ctrl-C. See docs/web.md.")]
    #[command(display_order = 5)]
    Serve {
        /// The run store (SQLite) to show; it need not exist yet.
        #[arg(long, default_value = "sinew.db", value_name = "PATH")]
        store: PathBuf,
        /// The address to listen on: 127.0.0.1 (this machine only), ::1, or e.g. 0.0.0.0 (every network; warns).
        #[arg(long, default_value = "127.0.0.1", value_name = "ADDRESS")]
        host: String,
        /// The TCP port; 0 picks a free one.
        #[arg(long, default_value_t = 7878)]
        port: u16,
        /// Let the browser write: save creature files into --creatures, and start, stop and resume evolutions into --store.
        #[arg(long)]
        allow_edit: bool,
        /// The folder the editor opens creature files from and saves them into (created with --allow-edit if missing).
        #[arg(long, value_name = "DIR")]
        creatures: Option<PathBuf>,
    },
    /// Measure speed: physics steps per second per core and 5 s walk evaluations per second.
    #[command(after_help = "Examples:
  sinew bench                      # the example quadruped (built in, so from any folder)
  sinew bench --all --json         # every example creature
  sinew bench my.toml --program my.json --threads 2

Figures are medians of --repeats samples of --sample-seconds each; machines
shared with other work give noisy figures. See BENCHMARKS.md.")]
    #[command(display_order = 10)]
    Bench(BenchArgs),
    /// Evaluate generations for `sinew evolve --evaluator` elsewhere: answer its requests on stdin and stdout with this machine's cores.
    #[command(after_help = "Examples:
  sinew evolve examples/creatures/quadruped.toml --evaluator \"ssh HOST sinew evaluator\"
  sinew evolve examples/creatures/quadruped.toml --evaluator \"sinew evaluator --threads 2\"

The run is bit for bit the run evaluated on the machine that runs `sinew
evolve`, which keeps the store. The protocol (JSON lines, so any program can
be an evaluator) is in docs/evolution.md, \"Evaluating elsewhere\".")]
    #[command(display_order = 11)]
    Evaluator {
        /// Worker threads (0 = one per core). Never changes the result.
        #[arg(long, short = 'j', value_name = "N", default_value_t = 0)]
        threads: usize,
    },
    /// Draw a program: a GIF animation, or a PNG or SVG strobe of its poses.
    #[command(after_help = "Examples:
  sinew render examples/creatures/inchworm.toml -p best.json -o walk.gif
  sinew render examples/creatures/inchworm.toml -p best.json -o walk.png --poses 8
  sinew render examples/creatures/inchworm.toml -p best.json -o walk.svg --size 1200x280
  sinew render --run 3 -o best.gif          # the best program of stored run 3
  sinew render --run 3 --generation 0 -o first.png

The format is the output's extension: .gif (animation, camera follows the
creature), .png or .svg (one strobe picture, older poses fading). A frame is
sampled every round(physics_hz / fps) physics steps of the same deterministic
playback `sinew run` uses. See docs/rendering.md for the legend.")]
    #[command(display_order = 3)]
    Render(Box<RenderArgs>),
    /// Export an animation for games and 3-D tools: glTF (.glb, .gltf) or keyframe JSON.
    #[command(after_help = "Examples:
  sinew export examples/creatures/quadruped.toml -p examples/programs/quadruped.json -o walk.glb
  sinew export --run 3 --cycle -o walk-cycle.glb        # one loopable cycle of run 3's best walk
  sinew export --run 3 --cycle --in-place -o cycle.gltf # the cycle on the spot, no root motion
  sinew export --run 3 -o walk.json --fps 30            # the sinew-animation keyframe JSON

The format is the output's extension. glTF has one node per bone (a rigid
limb in the z = 0 plane, translated and turned about z) with a box mesh,
LINEAR keyframes at --fps, times in seconds; --particles adds a node per
particle. --cycle finds the gait's period in its steady state and exports
one cycle that loops with the smallest pose error, with the root motion as
the root node's own track, and prints the loop error in metres. See
docs/export.md.")]
    #[command(display_order = 4)]
    Export(Box<ExportArgs>),
    /// Chart a run's statistics (SVG or PNG): fitness, its histogram and percentiles, program length, motion.
    #[command(after_help = "Examples:
  sinew plot --run 1 -o fitness.svg                              # best, mean, worst (the default kind)
  sinew plot --run 3 --store runs.db -o fitness.png --size 960x540
  sinew plot --run 3 --kind percentiles -o bands.svg             # 10-90% band, median, best, mean, worst
  sinew plot --run 3 --kind histogram -o last.png                # the latest generation's fitness
  sinew plot --run 3 --kind histogram --generation 0 -o first.png
  sinew plot --run 3 --kind length -o length.svg                 # program length: mean, median, min-max
  sinew plot --run 3 --kind measures --every 5 -o motion.png     # motion of every 5th generation's best

Kinds: fitness (best, mean and worst per generation), percentiles (the 10th to
90th percentile band of the population's fitness, its median, and best, mean,
worst), histogram (one generation's fitness on bins shared by the whole run,
so generations compare like with like; --generation, default the latest),
length (program length in op-codes: mean, median and the min-max band), and
measures (max tilt, turns, airborne share, Froude number and cost of transport
of each generation's best program, replayed as the run's task scores it;
--every N replays every Nth generation and the last). Runs recorded by an
older sinew have no per-individual fitness: their histogram, percentile and
length charts say so. The format is the output's extension. See
docs/rendering.md.")]
    #[command(display_order = 4)]
    Plot {
        /// Which run.
        #[command(flatten)]
        run: RunArg,
        /// The run store (SQLite).
        #[arg(long, default_value = "sinew.db", value_name = "PATH")]
        store: PathBuf,
        /// The chart to write: .svg or .png.
        #[arg(long, short = 'o', value_name = "OUT.svg|png")]
        output: PathBuf,
        /// Which chart.
        #[arg(long, default_value = "fitness", value_parser = ["fitness", "histogram", "percentiles", "length", "measures"])]
        kind: String,
        /// The generation of the histogram (--kind histogram), numbered from 0
        /// (the random first one). [default: the latest]
        #[arg(long, value_name = "G")]
        generation: Option<u32>,
        /// Replay every Nth generation's best and the last (--kind measures). [default: 1]
        #[arg(long, value_name = "N")]
        every: Option<u32>,
        /// Chart size in pixels, WIDTHxHEIGHT, each 16 to 4096. [default: 640x360; 640x720
        /// for --kind measures]
        #[arg(long, value_name = "WxH")]
        size: Option<String>,
    },
}

/// A stored run, by `--run ID` in every command that reads one.
#[derive(Debug, Clone, clap::Args)]
pub struct RunArg {
    /// The run's id (from `sinew runs list`).
    #[arg(
        long = "run",
        value_name = "RUN_ID",
        required_unless_present = "run_id"
    )]
    pub run: Option<String>,
    /// The older form: the run's id as the first argument (`sinew plot --run 3`).
    #[arg(value_name = "RUN_ID", hide = true, conflicts_with = "run")]
    pub run_id: Option<String>,
}

impl RunArg {
    /// The id as given, either way.
    #[must_use]
    pub fn id(&self) -> &str {
        self.run
            .as_deref()
            .or(self.run_id.as_deref())
            .unwrap_or_default()
    }
}

/// `sinew evolve ...`
#[derive(Debug, clap::Args)]
pub struct EvolveArgs {
    /// The creature file (TOML). Not needed with --resume.
    #[arg(required_unless_present = "resume")]
    pub creature: Option<PathBuf>,
    /// Every setting of the run.
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Continue a stored run from its last checkpoint, with its stored
    /// settings. With --generations N, extend it (finished or not) to N
    /// generations in all, exactly as if it had been started with N.
    ///
    /// Every other option of the run is refused beside it (they would make
    /// another run): see [`Cli::command_line`].
    #[arg(long, value_name = "RUN_ID", help_heading = OUTPUT)]
    pub resume: Option<String>,
    /// The run store (SQLite), created if missing.
    #[arg(long, default_value = "sinew.db", value_name = "PATH", help_heading = OUTPUT)]
    pub store: PathBuf,
    /// Evaluate each generation in another program instead of this
    /// machine's cores: COMMAND is started with the system shell and spoken
    /// to in JSON lines (docs/evolution.md, "Evaluating elsewhere"). The
    /// result is bit for bit the same. `python -m sinew evolve --ray` uses it.
    #[arg(long, value_name = "COMMAND", help_heading = BUDGET)]
    pub evaluator: Option<String>,
    /// Write the best program to this file (plays back with `sinew run`).
    /// Checked before the run starts. (`--out` is the older name.)
    #[arg(long, short = 'o', alias = "out", value_name = "BEST.json", help_heading = OUTPUT)]
    pub output: Option<PathBuf>,
    /// Print one JSON object with the result and history at the end.
    #[arg(long, help_heading = OUTPUT)]
    pub json: bool,
    /// No progress: only the final line (the run id and its best fitness).
    #[arg(long, short = 'q', help_heading = OUTPUT)]
    pub quiet: bool,
}

/// `sinew repertoire ...`
#[derive(Debug, clap::Args)]
pub struct RepertoireArgs {
    /// The creature file (TOML).
    pub creature: PathBuf,
    /// Every setting of the run, as `sinew evolve` takes them: the task and
    /// scoring (a steady walk), --population (programs a generation),
    /// --generations, --seed, --threads.
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Cells along the speed axis (1 to 256). [default: 10]
    #[arg(long, value_name = "N", help_heading = REPERTOIRE)]
    pub speed_cells: Option<usize>,
    /// The top of the speed axis, a Froude speed v / sqrt(g h0), above 0; a
    /// faster walk lands in the last cell. [default: the square root of the
    /// Froude limit, 0.71 at 0.5; 1 with --max-froude off]
    #[arg(long, value_name = "V", allow_negative_numbers = true, help_heading = REPERTOIRE)]
    pub max_speed: Option<f64>,
    /// A style axis beside the speed: `height` (the mean height of the
    /// centre of mass over its start, 0.4 to 1.2) or `airborne` (the share
    /// of steps off the ground, 0 to 0.3). [default: none, speed alone]
    #[arg(long, value_name = "height|airborne", value_parser = ["height", "airborne"], help_heading = REPERTOIRE)]
    pub style: Option<String>,
    /// Cells along the style axis (1 to 256). [default: 3]
    #[arg(long, value_name = "M", help_heading = REPERTOIRE)]
    pub style_cells: Option<usize>,
    /// Write every filled cell (its program, speed, fitness and motion) and
    /// the history as JSON. Checked before the run starts.
    #[arg(long, short = 'o', value_name = "REPERTOIRE.json", help_heading = OUTPUT)]
    pub output: Option<PathBuf>,
    /// Print the same JSON on stdout instead of the table.
    #[arg(long, help_heading = OUTPUT)]
    pub json: bool,
    /// No progress: only the summary line and the table.
    #[arg(long, short = 'q', help_heading = OUTPUT)]
    pub quiet: bool,
}

/// The settings of an evolution run, as flags: each overrides `--config`,
/// which overrides the defaults. The Python package's `Evolution` keyword
/// arguments are these, by the same names.
///
/// Help headings group them as a user thinks of a run: what is scored, how
/// much search, the GA's own knobs, the ground, and where results go.
#[derive(Debug, Default, Clone, clap::Args)]
pub struct SettingsArgs {
    /// A named set of settings, under every other flag given: `default`
    /// (sinew's own) or `paper` (the paper's model: instant uncapped muscles,
    /// no upright gate, no Froude limit, flight counted, no effort, roulette
    /// selection, crossover 0.9, clones kept, no elitism; docs/paper.md).
    /// [default: default]
    #[arg(long, value_name = "default|paper", help_heading = TASK)]
    pub preset: Option<String>,
    /// What to evolve for: walk (looped, fitness = distance, m), jump (played
    /// once, fitness = peak height gain, m) or climb (looped, fitness = final
    /// height gain, m). [default: walk]
    #[arg(long, value_parser = ["walk", "jump", "climb"], help_heading = TASK)]
    pub task: Option<String>,
    /// Simulated seconds per evaluation. [default: 5 for walk and climb, 3 for jump]
    #[arg(long, short = 's', allow_negative_numbers = true, help_heading = TASK)]
    pub seconds: Option<f64>,
    /// The upright gate, effort term and speed target.
    #[command(flatten)]
    pub scoring: ScoringArgs,
    /// Every muscle's contraction time, s (0..=60), replacing the creature's
    /// `[world] contraction_time` and each muscle's own; 0 is the paper's
    /// instant switch. [default: the creature's own]
    #[arg(long, value_name = "S", allow_negative_numbers = true, help_heading = TASK)]
    pub contraction_time: Option<f64>,
    /// `off` removes every force cap the creature sets (`max_force`,
    /// `max_torque`, `[world] muscle_strength`), as in the paper; `creature`
    /// keeps them. [default: creature]
    #[arg(long, value_name = "creature|off", help_heading = TASK)]
    pub force_caps: Option<String>,
    /// A TOML file with any of the settings (flags given here override it); see docs/evolution.md.
    #[arg(long, value_name = "FILE.toml", help_heading = TASK)]
    pub config: Option<PathBuf>,

    /// Programs per generation, over all islands (>= 2). [default: 480, eight islands of 60]
    #[arg(long, short = 'n', value_name = "N", help_heading = BUDGET)]
    pub population: Option<usize>,
    /// Generations to evaluate, counting the random first one (>= 1): they
    /// are numbered 0 to G - 1. [default: 50]
    #[arg(long, short = 'g', value_name = "G", help_heading = BUDGET)]
    pub generations: Option<u32>,
    /// Stop early once the best fitness reaches this value (m). [default: none]
    #[arg(long, alias = "target", value_name = "F", allow_negative_numbers = true, help_heading = BUDGET)]
    pub target_fitness: Option<f64>,
    /// Seed of the run's random generator; the same seed gives the same run. [default: 1]
    #[arg(long, help_heading = BUDGET)]
    pub seed: Option<u64>,
    /// Worker threads (0 = one per core). Never changes the result. [default: 0]
    #[arg(long, short = 'j', value_name = "N", help_heading = BUDGET)]
    pub threads: Option<usize>,

    /// Crossover probability per pair, 0..=1 (the paper's is 0.8 or more). [default: 0.7]
    #[arg(long, value_name = "P", allow_negative_numbers = true, help_heading = GA)]
    pub crossover: Option<f64>,
    /// Crossover: `one-point` cuts each parent at its own point (the
    /// paper's), `aligned` cuts both at the same op-code, so the op-codes
    /// after the cut play at the same time in the child as in its parent.
    /// [default: aligned]
    #[arg(long, value_name = "one-point|aligned", help_heading = GA)]
    pub crossover_kind: Option<String>,
    /// A child identical to a parent (an uncrossed pair no mutator changed):
    /// mutate it until it differs, or keep it and evaluate it again (the
    /// paper's GA). [default: mutate]
    #[arg(long, value_parser = ["mutate", "keep"], help_heading = GA)]
    pub clones: Option<String>,
    /// Probability of each of the four mutators per child, 0..=1 (sets all
    /// four). [default: insert, remove and swap 0.05, replace 0.1]
    #[arg(long, value_name = "P", allow_negative_numbers = true, help_heading = GA)]
    pub mutation: Option<f64>,
    /// Parent selection: tournament (best of 3), roulette (fitness-proportional,
    /// the paper's) or rank. [default: tournament]
    #[arg(long, value_parser = ["roulette", "tournament", "rank"], help_heading = GA)]
    pub selection: Option<String>,
    /// Best programs copied unchanged into the next generation (per island). [default: 2]
    #[arg(long, value_name = "N", help_heading = GA)]
    pub elitism: Option<usize>,
    /// Islands: split each generation into N populations bred apart, each
    /// island's best moving to the next every 10 generations, so one run
    /// keeps several families of gaits alive; 1 is one population, the
    /// paper's. [default: one per 60 programs, 4 at the default population]
    #[arg(long, value_name = "N", help_heading = GA)]
    pub islands: Option<usize>,
    /// Local search: the last island holds the generation's best and
    /// mutants of it made by edits that keep every other op-code at its tick
    /// (replace one, move two by one tick, or lengthen or shorten the loop at
    /// its end), so a good gait is refined without its timing wrecked; `off`
    /// breeds every island. Needs 2 islands or more; measured no better than
    /// breeding (docs/evolution.md). [default: off]
    #[arg(long, value_parser = ["on", "off"], help_heading = GA)]
    pub local_search: Option<String>,

    /// Evaluate every program on this ground (repeat for several): a
    /// terrain file of [[terrain]] tables (docs/terrain.md), or `flat`. Each
    /// replaces the creature's own [[world.terrain]]; see --terrain-score.
    /// [default: the creature's own ground]
    #[arg(long, value_name = "FILE.toml|flat", help_heading = TERRAIN)]
    pub terrain: Vec<String>,
    /// With several --terrain: a program's fitness is the mean over them
    /// or the min (its worst ground). [default: mean]
    #[arg(long, value_parser = ["mean", "min"], help_heading = TERRAIN)]
    pub terrain_score: Option<String>,
}

/// The help headings of `sinew evolve`.
const TASK: &str = "Task and scoring";
const BUDGET: &str = "Budget";
const GA: &str = "GA";
const TERRAIN: &str = "Terrain";
const OUTPUT: &str = "Store and output";
const REPERTOIRE: &str = "Repertoire grid";

impl SettingsArgs {
    /// The flags as the front end's input: the options, the terrains and `--config`.
    #[must_use]
    pub fn input(&self) -> sinew_frontend::SettingsInput {
        sinew_frontend::SettingsInput {
            options: self.options(),
            terrains: self.terrain.clone(),
            config: self.config.clone(),
        }
    }

    /// The flags as options (terrains and `--config` aside: they name files).
    #[must_use]
    pub fn options(&self) -> SettingsOptions {
        let mut options = SettingsOptions {
            preset: self.preset.clone(),
            task: self.task.clone(),
            population: self.population,
            generations: self.generations,
            target_fitness: self.target_fitness,
            seconds: self.seconds,
            seed: self.seed,
            threads: self.threads,
            crossover: self.crossover,
            clones: self.clones.clone(),
            mutation: self.mutation,
            selection: self.selection.clone(),
            elitism: self.elitism,
            islands: self.islands,
            crossover_kind: self.crossover_kind.clone(),
            local_search: self.local_search.clone(),
            terrain_score: self.terrain_score.clone(),
            contraction_time: self.contraction_time,
            force_caps: self.force_caps.clone(),
            ..SettingsOptions::default()
        };
        self.scoring.add_to(&mut options);
        options
    }
}

/// How a task judges a run beyond distance or height (see docs/evolution.md, "Believable gaits").
#[derive(Debug, Default, Clone, clap::Args)]
pub struct ScoringArgs {
    /// Upright gate: the run ends the moment the body tilts past DEG degrees
    /// (a walk scores its distance then, a jump scores 0). `off` for wheels,
    /// rollers and climbers. [default: 60 for walk and jump, off for climb]
    #[arg(long, value_name = "DEG|off", allow_negative_numbers = true, help_heading = TASK)]
    pub max_tilt: Option<String>,
    /// Froude limit F (walk): a walk faster than Froude number F (speed² /
    /// (g × starting height of the centre of mass)) earns only the distance
    /// it would cover at F. `off` for runners. [default: 0.5]
    #[arg(long, value_name = "F|off", allow_negative_numbers = true, help_heading = TASK)]
    pub max_froude: Option<String>,
    /// Walk: count the distance covered in flight (no part touching the
    /// floor). Without it a walk progresses on the ground only, so hopping
    /// and leaping do not pay; give this for hoppers and runners.
    #[arg(long, help_heading = TASK)]
    pub count_flight: bool,
    /// Effort weight W >= 0: fitness minus W × (muscle work / body weight, m),
    /// so that of two equal gaits the economical one wins; at 0.1 a gait with
    /// a cost of transport of 10 scores nothing. [default: 0.1 for walk, 0 otherwise]
    #[arg(long, value_name = "W", allow_negative_numbers = true, help_heading = TASK)]
    pub effort: Option<f64>,
    /// Speed target V (m/s, walk and climb): progress beyond V × time earns
    /// nothing, for a stroll or a trot instead of a sprint. [default: none]
    #[arg(long, value_name = "V", allow_negative_numbers = true, help_heading = TASK)]
    pub target_speed: Option<f64>,
    /// Walk and climb: `on` scores the gait the body settles into: the
    /// pace over the playback's last whole program periods (at least 1 s),
    /// paid in proportion to how nearly that span repeats itself, so a
    /// lunge, a fall or a walk that stops earns little. `off` scores the
    /// whole playback (as sinew did before). [default: on]
    #[arg(long, value_name = "on|off", help_heading = TASK)]
    pub steady: Option<String>,
}

impl ScoringArgs {
    /// Puts the scoring flags given into `options`.
    pub fn add_to(&self, options: &mut SettingsOptions) {
        options.max_tilt.clone_from(&self.max_tilt);
        options.max_froude.clone_from(&self.max_froude);
        options.count_flight = self.count_flight.then_some(true);
        options.effort = self.effort;
        options.target_speed = self.target_speed;
        options.steady.clone_from(&self.steady);
    }
}

/// `sinew bench ...`
#[derive(Debug, clap::Args)]
pub struct BenchArgs {
    /// The creature (TOML). [default: examples/creatures/quadruped.toml, or the same body built in
    /// when that file is not there]
    #[arg(conflicts_with = "all")]
    pub creature: Option<PathBuf>,
    /// The program to play (JSON). [default: examples/programs/<creature name>.json]
    #[arg(long, short = 'p', conflicts_with = "all")]
    pub program: Option<PathBuf>,
    /// Measure every creature in examples/creatures with its program in examples/programs.
    #[arg(long)]
    pub all: bool,
    /// Threads for the parallel figure (0 = one per core).
    #[arg(long, short = 'j', default_value_t = 0)]
    pub threads: usize,
    /// Samples per figure; the median is reported.
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub repeats: u64,
    /// Wall seconds per sample.
    #[arg(long, default_value_t = 1.0)]
    pub sample_seconds: f64,
    /// Print JSON (one object, or an array with --all).
    #[arg(long)]
    pub json: bool,
}

/// `sinew runs ...`
#[derive(Debug, Subcommand)]
pub enum RunsCommand {
    /// List the runs, newest first.
    List {
        /// The run store (SQLite).
        #[arg(long, default_value = "sinew.db", value_name = "PATH")]
        store: PathBuf,
        /// Print a JSON array instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Show one run: settings and per-generation history.
    #[command(after_help = "Example:\n  sinew runs show --run 3 --json")]
    Show {
        /// Which run.
        #[command(flatten)]
        run: RunArg,
        /// The run store (SQLite).
        #[arg(long, default_value = "sinew.db", value_name = "PATH")]
        store: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Export a run's best program (JSON) or its history (CSV).
    #[command(after_help = "Examples:
  sinew runs export --run 1 -o best.json             # the best program (--best, the default)
  sinew runs export --run 1 --history -o history.csv")]
    Export {
        /// Which run.
        #[command(flatten)]
        run: RunArg,
        /// The run store (SQLite).
        #[arg(long, default_value = "sinew.db", value_name = "PATH")]
        store: PathBuf,
        /// Export the best program of the run (the default).
        #[arg(long, conflicts_with = "history")]
        best: bool,
        /// Export the per-generation statistics as CSV.
        #[arg(long)]
        history: bool,
        /// The file to write.
        #[arg(long, short = 'o')]
        output: PathBuf,
    },
}

/// `sinew program ...`
#[derive(Debug, Subcommand)]
pub enum ProgramCommand {
    /// Print a random program for a creature (about a third "nothing" op-codes).
    #[command(
        after_help = "Example:\n  sinew program random examples/creatures/inchworm.toml --length 16 --seed 3 > random.json"
    )]
    Random {
        /// The creature file (TOML).
        creature: PathBuf,
        /// Number of op-codes.
        #[arg(long, short = 'l', default_value_t = 20)]
        length: usize,
        /// Random seed; the same seed gives the same program.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Fraction of "nothing" op-codes, 0 <= R < 1 (the paper's one third by default).
        #[arg(long, default_value_t = 1.0 / 3.0, allow_negative_numbers = true)]
        nothing_ratio: f64,
        /// Play once instead of looping (for jumps).
        #[arg(long)]
        once: bool,
    },
    /// List a program in words, with the time each op-code is issued (a run
    /// of "nothing" on one line).
    #[command(
        after_help = "Example:\n  sinew program explain examples/creatures/inchworm.toml -p examples/programs/inchworm.json"
    )]
    Explain {
        /// The creature file (TOML).
        creature: PathBuf,
        /// The program file (JSON).
        #[arg(long, short = 'p', required_unless_present = "program_file")]
        program: Option<PathBuf>,
        /// The older form: the program file as the second argument.
        #[arg(value_name = "PROGRAM", hide = true, conflicts_with = "program")]
        program_file: Option<PathBuf>,
    },
}

/// `sinew creature ...`
#[derive(Debug, Subcommand)]
pub enum CreatureCommand {
    /// Print a random creature (TOML) that stands at rest: a legged walker, a
    /// segmented worm or a crab, with knees that bend one way, limited hips and
    /// muscles across the joints.
    #[command(after_help = "Examples:
  sinew creature random --seed 7                      # any kind, drawn
  sinew creature random --seed 3 --kind legged --legs 4 --size 0.8 -o dog.toml
  sinew creature random --seed 5 --kind segmented --segments 6
  sinew creature random --seed 1 --kind crab

Whatever is left out is drawn: legs 2 to 6 (a crab 4 or 6), segments 3 to 8,
size 0.3 to 1.2 m (a segmented body 0.3 to 1.5 m). The same seed and flags
give the same file on every machine; its header says how it was made. Every
body passes `sinew check` and stands for 3 s with the empty program (a draw
that does not is drawn again). See docs/creature-format.md#random-creatures.")]
    Random {
        /// Random seed; the same seed (and flags) gives the same creature.
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// The kind of body: legged (a braced trunk on legs), segmented (a worm
        /// or caterpillar), crab (legs fanned out at both ends), or any.
        #[arg(long, default_value = "any", value_parser = ["legged", "segmented", "crab", "any"])]
        kind: String,
        /// Number of legs, 2 to 8 (legged, crab). [default: drawn]
        #[arg(long, value_name = "N")]
        legs: Option<u32>,
        /// Number of segments, 2 to 16 (segmented). [default: drawn]
        #[arg(long, value_name = "N")]
        segments: Option<u32>,
        /// Body length in metres, 0.1 to 10 (the width of the rest pose). [default: drawn]
        #[arg(long, value_name = "M", allow_negative_numbers = true)]
        size: Option<f64>,
        /// Write the creature to this file instead of stdout.
        #[arg(long, short = 'o', value_name = "FILE.toml")]
        output: Option<PathBuf>,
    },
}

/// `sinew export ...`
#[derive(Debug, clap::Args)]
pub struct ExportArgs {
    /// What to play: a creature and a program, or a stored run's best.
    #[command(flatten)]
    pub source: SourceArgs,
    /// The file to write: .glb (binary glTF), .gltf (text glTF, buffer embedded) or .json (sinew-animation).
    #[arg(long, short = 'o', value_name = "OUT.glb|gltf|json")]
    pub output: PathBuf,
    /// Simulated seconds to play, 0 < S <= 3600. [default: 5; with --run, the run's evaluation
    /// time; with --cycle at least 10, the time searched for a steady cycle]
    #[arg(long, short = 's', allow_negative_numbers = true)]
    pub seconds: Option<f64>,
    /// Keyframes per second, 1 to 500. Keyframes fall on simulated states.
    #[arg(long, default_value_t = 60)]
    pub fps: u32,
    /// Export one loopable cycle of a looped program, found in its steady state.
    #[arg(long)]
    pub cycle: bool,
    /// With --cycle: export a cycle even if the body stands still in it (an
    /// idle animation). Without it, a cycle that moves the body less than 1 %
    /// of its size per second is refused.
    #[arg(long, requires = "cycle")]
    pub allow_still: bool,
    /// Remove the root motion: the body moves on the spot (tracks relative to the centre of mass's x).
    #[arg(long)]
    pub in_place: bool,
    /// glTF: also a node per particle (translation only, a small cube).
    #[arg(long)]
    pub particles: bool,
}

/// What `render` and `export` play: CREATURE and --program, or --run ID
/// (a stored run's best program, with its creature and its task's upright
/// gate), on the creature's own ground or --terrain.
#[derive(Debug, clap::Args)]
pub struct SourceArgs {
    /// The creature file (TOML). Not needed with --run (the run's stored creature is used).
    #[arg(required_unless_present = "run", conflicts_with = "run")]
    pub creature: Option<PathBuf>,
    /// The program file (JSON). Not needed with --run.
    #[arg(
        long,
        short = 'p',
        required_unless_present = "run",
        conflicts_with = "run"
    )]
    pub program: Option<PathBuf>,
    /// Play the best program of a stored run (instead of CREATURE and
    /// --program): its creature, its task's upright gate.
    #[arg(long, value_name = "RUN_ID")]
    pub run: Option<String>,
    /// With --run: the generation whose best program to play, numbered
    /// from 0 (the random first one). [default: the run's best generation]
    #[arg(long, requires = "run")]
    pub generation: Option<u32>,
    /// Play on this ground instead of the creature's own (or the run's): a
    /// terrain file of [[terrain]] tables (docs/terrain.md), or `flat`.
    #[arg(long, value_name = "FILE.toml|flat")]
    pub terrain: Option<String>,
    /// The run store (SQLite), read with --run.
    #[arg(long, default_value = "sinew.db", value_name = "PATH")]
    pub store: PathBuf,
}

/// `sinew render ...`
#[derive(Debug, clap::Args)]
pub struct RenderArgs {
    /// What to play: a creature and a program, or a stored run's best.
    #[command(flatten)]
    pub source: SourceArgs,
    /// The picture to write: .gif (animation), .png or .svg (strobe).
    #[arg(long, short = 'o', value_name = "OUT.gif|png|svg")]
    pub output: PathBuf,
    /// Simulated time to play, in seconds (0 < S <= 3600). [default: 5; with --run, the run's
    /// evaluation time]
    #[arg(long, short = 's', allow_negative_numbers = true)]
    pub seconds: Option<f64>,
    /// Frames per second of simulated time, 1 to 50 (GIF frames; the strobe's path detail).
    #[arg(long, default_value_t = 30)]
    pub fps: u32,
    /// Picture size in pixels, WIDTHxHEIGHT, each 16 to 4096.
    #[arg(long, default_value = "640x360", value_name = "WxH")]
    pub size: String,
    /// Poses drawn in a PNG or SVG strobe, 1 to 100.
    #[arg(long, default_value_t = 10)]
    pub poses: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_option_is_a_flag_of_evolve() {
        let cli = Cli::command_line();
        let evolve = cli.find_subcommand("evolve").expect("evolve");
        for o in SettingsOptions::LIST {
            let arg = evolve
                .get_arguments()
                .find(|a| a.get_id() == o.name)
                .unwrap_or_else(|| panic!("`sinew evolve` has no {}", o.flag()));
            assert_eq!(arg.get_long(), Some(&o.flag()[2..]), "{}", o.name);
            for alias in o.aliases {
                assert!(
                    arg.get_all_aliases().is_some_and(|a| a.contains(alias)),
                    "{} lacks its alias --{alias}",
                    o.flag()
                );
            }
        }
    }

    #[test]
    fn resume_refuses_what_would_make_another_run() {
        let parse = |extra: &[&str]| {
            let mut argv = vec!["sinew", "evolve", "--resume", "3"];
            argv.extend_from_slice(extra);
            Cli::parse_argv(argv)
        };
        assert!(parse(&[]).is_ok());
        assert!(parse(&["--generations", "80", "--threads", "2"]).is_ok());
        for refused in [
            &["--seed", "2"][..],
            &["--terrain", "flat"],
            &["--terrain-score", "min"],
            &["--count-flight"],
            &["--config", "x.toml"],
            &["c.toml"],
        ] {
            let err = parse(refused).expect_err(refused[0]);
            assert_eq!(
                err.kind(),
                clap::error::ErrorKind::ArgumentConflict,
                "{refused:?}"
            );
        }
    }
}
