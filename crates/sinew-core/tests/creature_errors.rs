//! Every way a creature file (or a program file) can be wrong gets its own
//! test: the kind of problem, a message that names the offending thing, the
//! line and column it points at, and the hint where one is promised.
//!
//! Expected places are computed from each test's own source text (the first
//! or n-th occurrence of a marker string), never hard-coded.

use sinew_core::{Creature, CreatureError, Problem, ProblemKind, Program};

/// Three particles, `a` at the origin, `b` to its right and `c` above `b`.
const BASE: &str = r#"name = "test"

[[particle]]
name = "a"
position = [0.0, 0.0]

[[particle]]
name = "b"
position = [1.0, 0.0]

[[particle]]
name = "c"
position = [1.0, 1.0]
"#;

/// `BASE` followed by `rest`.
fn with(rest: &str) -> String {
    format!("{BASE}\n{rest}")
}

/// The 1-based line and column of the `n`-th (0-based) occurrence of `needle` in `source`.
fn place_nth(source: &str, needle: &str, n: usize) -> (usize, usize) {
    let (offset, _) = source
        .match_indices(needle)
        .nth(n)
        .unwrap_or_else(|| panic!("test source has no occurrence {n} of {needle:?}"));
    let before = &source[..offset];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().unwrap_or("").chars().count() + 1;
    (line, column)
}

/// The line and column of the first occurrence of `needle`.
fn place(source: &str, needle: &str) -> (usize, usize) {
    place_nth(source, needle, 0)
}

/// The creature error for a source that must be refused.
fn refuse(source: &str) -> CreatureError {
    match Creature::from_toml(source) {
        Ok(c) => panic!("accepted a bad creature {:?}:\n{source}", c.name()),
        Err(e) => e,
    }
}

/// The one problem of a source that must be refused for exactly one reason.
fn only(source: &str) -> Problem {
    let e = refuse(source);
    assert_eq!(
        e.problems.len(),
        1,
        "expected one problem, got {:#?}",
        e.problems
    );
    e.problems.into_iter().next().expect("one problem")
}

/// Asserts a problem's kind, that its message contains every one of `says`,
/// and that it points at the `n`-th occurrence of `at` in `source`.
#[track_caller]
fn assert_problem(p: &Problem, source: &str, kind: ProblemKind, says: &[&str], at: &str, n: usize) {
    assert_eq!(p.kind, kind, "{p:#?}");
    for s in says {
        assert!(
            p.message.contains(s),
            "message {:?} should contain {s:?}",
            p.message
        );
    }
    assert_eq!(
        p.line_column(source),
        Some(place_nth(source, at, n)),
        "{p:#?} should point at occurrence {n} of {at:?}"
    );
}

/// Asserts that the problem has a hint containing `hint`.
#[track_caller]
fn assert_help(p: &Problem, hint: &str) {
    let help = p
        .help
        .as_deref()
        .unwrap_or_else(|| panic!("no help in {p:#?}"));
    assert!(help.contains(hint), "help {help:?} should contain {hint:?}");
}

/// The line of the `n`-th occurrence of `needle` (for problems that point at a whole table).
fn line_nth(source: &str, needle: &str, n: usize) -> usize {
    place_nth(source, needle, n).0
}

// ---------------------------------------------------------------- TOML syntax

#[test]
fn toml_syntax_error_points_at_the_bad_token() {
    let src = with("[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = = 3.0\n");
    let p = only(&src);
    assert_eq!(p.kind, ProblemKind::Syntax, "{p:#?}");
    assert!(p.message.starts_with("TOML syntax error"), "{}", p.message);
    let (line, _) = p.line_column(&src).expect("a place");
    assert_eq!(line, line_nth(&src, "stiffness = =", 0));
    assert!(p.help.is_some(), "a syntax error should carry a hint");
}

#[test]
fn unterminated_string_is_a_syntax_error_on_its_line() {
    let src = "name = \"worm\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.0]\n";
    let p = only(src);
    assert_eq!(p.kind, ProblemKind::Syntax, "{p:#?}");
    assert_eq!(p.line_column(src).expect("a place").0, 1);
}

#[test]
fn unclosed_list_is_a_syntax_error() {
    let src = "name = \"worm\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.0\n";
    let p = only(src);
    assert_eq!(p.kind, ProblemKind::Syntax, "{p:#?}");
    assert!(p.line_column(src).expect("a place").0 >= 4);
}

#[test]
fn duplicate_key_names_the_key() {
    let src = "name = \"one\"\nname = \"two\"\n";
    let p = only(src);
    assert_problem(
        &p,
        src,
        ProblemKind::Syntax,
        &["duplicate key `name`"],
        "name = \"two\"",
        0,
    );
    assert_help(&p, "only once");
}

// ---------------------------------------------------------------- unknown keys

#[test]
fn unknown_key_in_spring_suggests_stiffness() {
    let src = with("[[spring]]\nbetween = [\"a\", \"b\"]\nstifness = 300.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownKey,
        &["`stifness`", "[[spring]]"],
        "stifness",
        0,
    );
    assert_eq!(p.help.as_deref(), Some("did you mean `stiffness`?"));
}

#[test]
fn unknown_key_in_world_suggests_friction() {
    let src = with("[world]\nfricton = 0.5\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownKey,
        &["`fricton`", "[world]"],
        "fricton",
        0,
    );
    assert_eq!(p.help.as_deref(), Some("did you mean `friction`?"));
}

#[test]
fn unknown_key_in_world_segment_suggests_friction() {
    let src = with(
        "[world]\nfriction = 0.5\n\n[[world.segment]]\nfrom = [0.0, 0.0]\nto = [1.0, 0.0]\nfrction = 0.2\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownKey,
        &["`frction`", "[[world.segment]]"],
        "frction",
        0,
    );
    assert_eq!(p.help.as_deref(), Some("did you mean `friction`?"));
}

#[test]
fn unknown_key_in_simulation_suggests_physics_hz() {
    let src = with("[simulation]\nphysic_hz = 1000\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownKey,
        &["`physic_hz`", "[simulation]"],
        "physic_hz",
        0,
    );
    assert_eq!(p.help.as_deref(), Some("did you mean `physics_hz`?"));
}

#[test]
fn unknown_key_without_close_match_lists_the_allowed_keys() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [2.0, 0.0]\ncolour = \"red\"\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownKey,
        &["`colour`", "[[particle]]"],
        "colour",
        0,
    );
    assert_help(&p, "name, position, mass");
}

#[test]
fn unknown_top_level_table_is_named() {
    let src = with("[colours]\nbody = \"green\"\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownKey,
        &["unknown table `colours`", "top level"],
        "colours",
        0,
    );
    assert_help(&p, "particle, bone, joint, spring, torsion_spring, claw");
}

#[test]
fn misspelt_array_table_suggests_the_real_one() {
    let src = with("[[sping]]\nbetween = [\"a\", \"b\"]\nstiffness = 1.0\n");
    let p = only(&src);
    assert_problem(&p, &src, ProblemKind::UnknownKey, &["`sping`"], "sping", 0);
    assert_eq!(p.help.as_deref(), Some("did you mean `spring`?"));
}

// ---------------------------------------------------------------- missing and wrong-typed values

#[test]
fn empty_file_is_missing_its_name() {
    let p = only("");
    assert_eq!(p.kind, ProblemKind::MissingKey);
    assert!(p.message.contains("`name`"), "{}", p.message);
    assert_eq!(p.line_column(""), Some((1, 1)));
    assert_help(&p, "name = ");
}

#[test]
fn particle_without_position_is_missing_a_key() {
    let src = with("[[particle]]\nname = \"d\"\n");
    let p = only(&src);
    assert_eq!(p.kind, ProblemKind::MissingKey, "{p:#?}");
    assert!(
        p.message.contains("`position`") && p.message.contains("[[particle]]"),
        "{}",
        p.message
    );
    // The problem points at the table that lacks the key: the fourth [[particle]].
    assert_eq!(
        p.line_column(&src).map(|(l, _)| l),
        Some(line_nth(&src, "[[particle]]", 3))
    );
    assert_help(&p, "add `position = ...`");
}

#[test]
fn spring_without_stiffness_is_missing_a_key() {
    let src = with("[[spring]]\nbetween = [\"a\", \"b\"]\n");
    let p = only(&src);
    assert_eq!(p.kind, ProblemKind::MissingKey, "{p:#?}");
    assert!(p.message.contains("`stiffness`"), "{}", p.message);
    assert_eq!(
        p.line_column(&src).map(|(l, _)| l),
        Some(line_nth(&src, "[[spring]]", 0))
    );
}

#[test]
fn joint_without_min_angle_is_missing_a_key() {
    let src = with("[[joint]]\nparticles = [\"a\", \"b\", \"c\"]\nmax_angle = 10.0\n");
    let p = only(&src);
    assert_eq!(p.kind, ProblemKind::MissingKey, "{p:#?}");
    assert!(p.message.contains("`min_angle`"), "{}", p.message);
}

#[test]
fn string_mass_is_a_wrong_type_naming_the_key() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [2.0, 0.0]\nmass = \"heavy\"\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`mass`", "a number", "\"heavy\""],
        "\"heavy\"",
        0,
    );
    assert_help(&p, "as a number");
}

#[test]
fn numeric_name_is_a_wrong_type() {
    let src = "name = 42\n";
    let p = only(src);
    assert_problem(
        &p,
        src,
        ProblemKind::WrongType,
        &["`name`", "a string", "42"],
        "42",
        0,
    );
}

#[test]
fn fractional_physics_hz_is_a_wrong_type() {
    let src = with("[simulation]\nphysics_hz = 250.5\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`physics_hz`", "whole number", "250.5"],
        "250.5",
        0,
    );
}

#[test]
fn between_written_as_a_string_is_a_wrong_type() {
    let src = with("[[bone]]\nbetween = \"a b\"\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`between`", "list"],
        "\"a b\"",
        0,
    );
}

#[test]
fn text_inside_a_position_is_a_wrong_type() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [2.0, \"up\"]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["every entry of `position`", "a number", "\"up\""],
        "\"up\"",
        0,
    );
}

#[test]
fn a_number_for_a_list_of_tables_asks_for_headers() {
    let src = "name = \"t\"\nparticle = 3\n";
    let p = only(src);
    assert_problem(
        &p,
        src,
        ProblemKind::WrongType,
        &[
            "`particle` must be a list of tables, each written under a [[particle]] header",
            "3",
        ],
        "3",
        0,
    );
}

#[test]
fn a_number_for_a_plain_list_asks_for_square_brackets() {
    let src = with("[[particle]]\nname = \"d\"\nposition = 3\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`position` in a [[particle]] table must be a list in square brackets"],
        "3",
        0,
    );
}

#[test]
fn a_number_for_a_switch_asks_for_a_boolean() {
    let src = with("[senses]\njoints = 3\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`joints` in [senses] must be a boolean, not the whole number 3"],
        "3",
        0,
    );
}

#[test]
fn a_number_for_a_table_asks_for_a_table() {
    let src = "name = \"t\"\nworld = 3\n";
    let p = only(src);
    assert_problem(
        &p,
        src,
        ProblemKind::WrongType,
        &["`world` must be a table, not the whole number 3"],
        "3",
        0,
    );
}

#[test]
fn single_table_written_as_array_of_tables() {
    let src = with("[[simulation]]\nphysics_hz = 500\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`simulation`", "[[simulation]]"],
        "[[simulation]]",
        0,
    );
    assert_help(&p, "[simulation]");
}

#[test]
fn array_of_tables_written_as_single_table() {
    let src = with("[world.segment]\nfrom = [0.0, 0.0]\nto = [1.0, 0.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`world.segment`"],
        "[world.segment]",
        0,
    );
    assert_help(&p, "[[world.segment]]");
}

// ---------------------------------------------------------------- duplicate names

#[test]
fn duplicate_particle_name_points_at_the_second() {
    let src = with("[[particle]]\nname = \"b\"\nposition = [3.0, 0.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::DuplicateName,
        &["duplicate particle name `b`"],
        "\"b\"",
        1,
    );
    // The hint gives the line of the first definition.
    assert_help(
        &p,
        &format!("first defined on line {}", line_nth(&src, "\"b\"", 0)),
    );
}

#[test]
fn duplicate_spring_name_is_reported() {
    let src = with(
        "[[spring]]\nname = \"pull\"\nbetween = [\"a\", \"b\"]\nstiffness = 1.0\n\n[[spring]]\nname = \"pull\"\nbetween = [\"b\", \"c\"]\nstiffness = 1.0\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::DuplicateName,
        &["duplicate spring name `pull`"],
        "\"pull\"",
        1,
    );
    assert_help(&p, &format!("line {}", line_nth(&src, "\"pull\"", 0)));
}

#[test]
fn duplicate_spring_name_is_reported_even_when_another_spring_is_broken() {
    let src = with(
        "[[spring]]\nname = \"pull\"\nbetween = [\"a\", \"b\"]\nstiffness = 1.0\n\n[[spring]]\nname = \"pull\"\nbetween = [\"b\", \"zz\"]\nstiffness = 1.0\n",
    );
    let e = refuse(&src);
    let kinds: Vec<ProblemKind> = e.problems.iter().map(|p| p.kind).collect();
    assert_eq!(
        kinds,
        [ProblemKind::DuplicateName, ProblemKind::UnknownParticle],
        "{:#?}",
        e.problems
    );
}

#[test]
fn duplicate_torsion_spring_name_is_reported() {
    let src = with(
        "[[torsion_spring]]\nname = \"knee\"\nparticles = [\"a\", \"b\", \"c\"]\nstiffness = 1.0\n\n[[torsion_spring]]\nname = \"knee\"\nparticles = [\"c\", \"b\", \"a\"]\nstiffness = 1.0\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::DuplicateName,
        &["duplicate torsion spring name `knee`"],
        "\"knee\"",
        1,
    );
}

#[test]
fn duplicate_claw_name_is_reported() {
    let src = with(
        "[[claw]]\nname = \"foot\"\nparticle = \"a\"\n\n[[claw]]\nname = \"foot\"\nparticle = \"b\"\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::DuplicateName,
        &["duplicate claw name `foot`"],
        "\"foot\"",
        1,
    );
}

#[test]
fn two_claws_on_one_particle_are_refused() {
    let src = with("[[claw]]\nparticle = \"a\"\n\n[[claw]]\nparticle = \"a\"\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::DuplicateName,
        &["particle `a` has more than one claw"],
        "\"a\"",
        2,
    );
    assert_help(&p, "at most one claw");
}

// ---------------------------------------------------------------- unknown particles

#[test]
fn bone_to_unknown_particle_suggests_the_close_name() {
    let src = with("[[bone]]\nbetween = [\"a\", \"bb\"]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownParticle,
        &["bone", "unknown particle `bb`"],
        "\"bb\"",
        0,
    );
    assert_eq!(p.help.as_deref(), Some("did you mean `b`?"));
}

#[test]
fn unknown_particle_without_close_match_lists_the_particles() {
    let src = with("[[spring]]\nbetween = [\"a\", \"elbow\"]\nstiffness = 5.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownParticle,
        &["spring", "`elbow`"],
        "\"elbow\"",
        0,
    );
    assert_help(&p, "the particles are: a, b, c");
}

#[test]
fn joint_and_torsion_spring_to_unknown_particles() {
    let src = with(
        "[[joint]]\nparticles = [\"a\", \"knee\", \"c\"]\nmin_angle = -90.0\nmax_angle = 90.0\n\n[[torsion_spring]]\nparticles = [\"a\", \"b\", \"toe\"]\nstiffness = 2.0\n",
    );
    let e = refuse(&src);
    assert_eq!(e.problems.len(), 2, "{:#?}", e.problems);
    assert_problem(
        &e.problems[0],
        &src,
        ProblemKind::UnknownParticle,
        &["joint", "`knee`"],
        "\"knee\"",
        0,
    );
    assert_problem(
        &e.problems[1],
        &src,
        ProblemKind::UnknownParticle,
        &["torsion spring", "`toe`"],
        "\"toe\"",
        0,
    );
}

#[test]
fn claw_on_unknown_particle() {
    let src = with("[[claw]]\nparticle = \"cc\"\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::UnknownParticle,
        &["claw", "`cc`"],
        "\"cc\"",
        0,
    );
    assert_eq!(p.help.as_deref(), Some("did you mean `c`?"));
}

// ---------------------------------------------------------------- self references and zero lengths

#[test]
fn bone_from_a_particle_to_itself() {
    let src = with("[[bone]]\nbetween = [\"b\", \"b\"]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::SelfReference,
        &["bone", "`b` twice"],
        "\"b\"",
        2,
    );
    assert!(p.help.is_some());
}

#[test]
fn spring_from_a_particle_to_itself() {
    let src = with("[[spring]]\nbetween = [\"c\", \"c\"]\nstiffness = 10.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::SelfReference,
        &["spring", "`c` twice"],
        "\"c\"",
        2,
    );
}

#[test]
fn joint_naming_a_particle_twice() {
    let src =
        with("[[joint]]\nparticles = [\"a\", \"b\", \"a\"]\nmin_angle = 0.0\nmax_angle = 10.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::SelfReference,
        &["joint", "`a` twice"],
        "\"a\"",
        2,
    );
}

/// `BASE` plus a particle `d` at the same place as `a`.
fn with_twin(rest: &str) -> String {
    with(&format!(
        "[[particle]]\nname = \"d\"\nposition = [0.0, 0.0]\n\n{rest}"
    ))
}

#[test]
fn zero_length_bone() {
    let src = with_twin("[[bone]]\nbetween = [\"a\", \"d\"]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::ZeroLength,
        &["bone", "`a`", "`d`", "zero length"],
        "[\"a\", \"d\"]",
        0,
    );
    assert_help(&p, "move one of the particles");
}

#[test]
fn zero_length_spring() {
    let src = with_twin("[[spring]]\nbetween = [\"d\", \"a\"]\nstiffness = 1.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::ZeroLength,
        &["spring", "`d`", "`a`"],
        "[\"d\", \"a\"]",
        0,
    );
}

#[test]
fn zero_length_joint_arm() {
    let src = with_twin(
        "[[joint]]\nparticles = [\"d\", \"a\", \"b\"]\nmin_angle = -10.0\nmax_angle = 10.0\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::ZeroLength,
        &["joint arm", "`d`", "`a`"],
        "[\"d\", \"a\", \"b\"]",
        0,
    );
}

#[test]
fn zero_length_segment() {
    let src = with("[[world.segment]]\nfrom = [2.0, 0.5]\nto = [2.0, 0.5]\n");
    let p = only(&src);
    assert_eq!(p.kind, ProblemKind::ZeroLength, "{p:#?}");
    assert!(p.message.contains("segment"), "{}", p.message);
    assert_eq!(
        p.line_column(&src).map(|(l, _)| l),
        Some(line_nth(&src, "[[world.segment]]", 0))
    );
    assert_help(&p, "two different end points");
}

#[test]
fn bad_position_does_not_also_claim_zero_length() {
    // `d`'s position is refused; its stand-in at the origin must not make the
    // bone to `a` (also at the origin) look zero-length.
    let src = with(
        "[[particle]]\nname = \"d\"\nposition = [nan, 0.0]\n\n[[bone]]\nbetween = [\"a\", \"d\"]\n",
    );
    let p = only(&src);
    assert_eq!(p.kind, ProblemKind::NotFinite, "{p:#?}");
}

// ---------------------------------------------------------------- numbers

#[test]
fn zero_mass() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [2.0, 0.0]\nmass = 0.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::NonPositiveMass,
        &["particle `d`", "mass 0"],
        "0.0\n",
        0,
    );
    assert_help(&p, "positive mass");
}

#[test]
fn negative_mass() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [2.0, 0.0]\nmass = -2.5\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::NonPositiveMass,
        &["particle `d`", "-2.5"],
        "-2.5",
        0,
    );
}

#[test]
fn nan_position() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [nan, 0.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::NotFinite,
        &["position of particle `d`", "NaN"],
        "nan",
        0,
    );
    assert_help(&p, "nan and inf are not allowed");
}

#[test]
fn infinite_mass() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [2.0, 0.0]\nmass = inf\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::NotFinite,
        &["mass of particle `d`", "inf"],
        "inf",
        0,
    );
}

#[test]
fn non_finite_world_and_spring_numbers() {
    let src = with(
        "[world]\ngravity = [0.0, -inf]\nground = nan\n\n[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = nan\n",
    );
    let e = refuse(&src);
    assert_eq!(e.problems.len(), 3, "{:#?}", e.problems);
    assert_problem(
        &e.problems[0],
        &src,
        ProblemKind::NotFinite,
        &["gravity", "-inf"],
        "-inf",
        0,
    );
    assert_problem(
        &e.problems[1],
        &src,
        ProblemKind::NotFinite,
        &["ground", "NaN"],
        "nan",
        0,
    );
    assert_problem(
        &e.problems[2],
        &src,
        ProblemKind::NotFinite,
        &["stiffness", "NaN"],
        "nan",
        1,
    );
}

#[test]
fn negative_stiffness() {
    let src = with("[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = -300.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["stiffness", "-300", "greater than 0"],
        "-300.0",
        0,
    );
    assert_help(&p, "greater than 0");
}

#[test]
fn zero_stiffness() {
    let src = with("[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 0.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["stiffness is 0", "greater than 0"],
        "0.0\n",
        0,
    );
}

#[test]
fn negative_damping() {
    let src = with("[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 10.0\ndamping = -1.5\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["damping", "-1.5", "0 or more"],
        "-1.5",
        0,
    );
}

#[test]
fn torsion_spring_negative_stiffness_and_damping() {
    let src = with(
        "[[torsion_spring]]\nparticles = [\"a\", \"b\", \"c\"]\nstiffness = -2.0\ndamping = -0.1\n",
    );
    let e = refuse(&src);
    assert_eq!(e.problems.len(), 2, "{:#?}", e.problems);
    assert_problem(
        &e.problems[0],
        &src,
        ProblemKind::OutOfRange,
        &["stiffness", "-2"],
        "-2.0",
        0,
    );
    assert_problem(
        &e.problems[1],
        &src,
        ProblemKind::OutOfRange,
        &["damping", "-0.1"],
        "-0.1",
        0,
    );
}

#[test]
fn friction_above_one() {
    let src = with("[world]\nfriction = 1.5\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["friction is 1.5", "from 0 to 1"],
        "1.5",
        0,
    );
    assert_help(&p, "from 0 to 1");
}

#[test]
fn segment_friction_below_zero() {
    let src = with("[[world.segment]]\nfrom = [0.0, 0.0]\nto = [1.0, 1.0]\nfriction = -0.2\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["segment friction", "-0.2"],
        "-0.2",
        0,
    );
}

#[test]
fn negative_air_damping_and_grip_distance() {
    let src = with("[world]\nair_damping = -1.0\ngrip_distance = -0.5\n");
    let e = refuse(&src);
    assert_eq!(e.problems.len(), 2, "{:#?}", e.problems);
    assert_problem(
        &e.problems[0],
        &src,
        ProblemKind::OutOfRange,
        &["air_damping", "-1"],
        "-1.0",
        0,
    );
    assert_problem(
        &e.problems[1],
        &src,
        ProblemKind::OutOfRange,
        &["grip_distance", "-0.5"],
        "-0.5",
        0,
    );
}

#[test]
fn spring_ratios_out_of_range() {
    let src = with(
        "[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 10.0\ncontracted = 1.5\nstretched = 0.5\n",
    );
    let e = refuse(&src);
    assert_eq!(e.problems.len(), 2, "{:#?}", e.problems);
    assert_problem(
        &e.problems[0],
        &src,
        ProblemKind::OutOfRange,
        &["contracted", "1.5"],
        "1.5",
        0,
    );
    assert_problem(
        &e.problems[1],
        &src,
        ProblemKind::OutOfRange,
        &["stretched", "0.5"],
        "0.5",
        0,
    );
}

#[test]
fn physics_hz_zero() {
    let src = with("[simulation]\nphysics_hz = 0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["physics_hz is 0", "from 1 to 100000"],
        "0\n",
        0,
    );
    assert_help(&p, "default 500");
}

#[test]
fn opcode_hz_and_iterations_out_of_range() {
    let src = with("[simulation]\nopcode_hz = 100001\niterations = -3\n");
    let e = refuse(&src);
    assert_eq!(e.problems.len(), 2, "{:#?}", e.problems);
    assert_problem(
        &e.problems[0],
        &src,
        ProblemKind::OutOfRange,
        &["opcode_hz", "100001"],
        "100001",
        0,
    );
    assert_problem(
        &e.problems[1],
        &src,
        ProblemKind::OutOfRange,
        &["iterations", "-3"],
        "-3",
        0,
    );
}

#[test]
fn coordinates_far_away_are_refused() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [2.0e7, 0.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["position of particle `d`"],
        "[2.0e7",
        0,
    );
}

// ---------------------------------------------------------------- joints and torsion springs

#[test]
fn joint_min_angle_above_max_angle() {
    let src =
        with("[[joint]]\nparticles = [\"a\", \"b\", \"c\"]\nmin_angle = 30.0\nmax_angle = -30.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::JointRange,
        &["min_angle (30°)", "max_angle (-30°)"],
        "30.0",
        0,
    );
    assert_help(&p, "swap the two values");
}

#[test]
fn joint_min_angle_out_of_range() {
    let src = with(
        "[[joint]]\nparticles = [\"a\", \"b\", \"c\"]\nmin_angle = -190.0\nmax_angle = 30.0\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["min_angle is -190", "from -180 to 180"],
        "-190.0",
        0,
    );
}

#[test]
fn torsion_angle_out_of_range() {
    let src = with(
        "[[torsion_spring]]\nparticles = [\"a\", \"b\", \"c\"]\nstiffness = 1.0\ncontracted_angle = 200.0\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["contracted_angle is 200", "from -180 to 180"],
        "200.0",
        0,
    );
}

#[test]
fn joint_with_two_particles() {
    let src = with("[[joint]]\nparticles = [\"a\", \"b\"]\nmin_angle = -10.0\nmax_angle = 10.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongCount,
        &["joint", "exactly three particles", "names 2"],
        "[\"a\", \"b\"]",
        0,
    );
    assert_help(&p, "particles = [\"a\", \"b\", \"c\"]");
}

#[test]
fn joint_with_four_particles() {
    let src = with_twin(
        "[[joint]]\nparticles = [\"a\", \"b\", \"c\", \"d\"]\nmin_angle = -10.0\nmax_angle = 10.0\n",
    );
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongCount,
        &["joint", "names 4"],
        "[\"a\", \"b\", \"c\", \"d\"]",
        0,
    );
}

#[test]
fn torsion_spring_with_two_particles() {
    let src = with("[[torsion_spring]]\nparticles = [\"a\", \"b\"]\nstiffness = 1.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongCount,
        &["torsion spring", "exactly three particles", "names 2"],
        "[\"a\", \"b\"]",
        0,
    );
}

#[test]
fn bone_with_three_particles() {
    let src = with("[[bone]]\nbetween = [\"a\", \"b\", \"c\"]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongCount,
        &["bone", "exactly two particles", "names 3"],
        "[\"a\", \"b\", \"c\"]",
        0,
    );
    assert_help(&p, "between = [\"a\", \"b\"]");
}

// ---------------------------------------------------------------- positions

#[test]
fn position_of_three_numbers() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [1.0, 2.0, 3.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongCount,
        &["position of particle `d`", "two numbers", "has 3"],
        "[1.0, 2.0, 3.0]",
        0,
    );
    assert_help(&p, "[x, y]");
}

#[test]
fn position_of_one_number() {
    let src = with("[[particle]]\nname = \"d\"\nposition = [1.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongCount,
        &["position of particle `d`", "has 1"],
        "[1.0]",
        0,
    );
}

#[test]
fn empty_position() {
    let src = with("[[particle]]\nname = \"d\"\nposition = []\n");
    let p = only(&src);
    assert_problem(&p, &src, ProblemKind::WrongCount, &["has 0"], "[]", 0);
}

#[test]
fn position_that_is_a_single_number() {
    let src = with("[[particle]]\nname = \"d\"\nposition = 2.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongType,
        &["`position`", "list", "2"],
        "2.0\n",
        0,
    );
}

#[test]
fn gravity_of_three_numbers() {
    let src = with("[world]\ngravity = [0.0, -9.81, 0.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::WrongCount,
        &["gravity", "two numbers"],
        "[0.0, -9.81, 0.0]",
        0,
    );
}

// ---------------------------------------------------------------- names and emptiness

#[test]
fn empty_creature_name() {
    let src = BASE.replacen("name = \"test\"", "name = \"\"", 1);
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["`name` is empty"],
        "\"\"",
        0,
    );
    assert_help(&p, "give the creature a name");
}

#[test]
fn empty_particle_name() {
    let src = with("[[particle]]\nname = \"\"\nposition = [2.0, 0.0]\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["particle name is empty"],
        "\"\"",
        0,
    );
}

#[test]
fn blank_spring_name() {
    let src = with("[[spring]]\nname = \"  \"\nbetween = [\"a\", \"b\"]\nstiffness = 1.0\n");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["empty spring name"],
        "\"  \"",
        0,
    );
    assert_help(&p, "remove the `name` key");
}

#[test]
fn creature_without_particles() {
    let src = "name = \"ghost\"\n";
    let p = only(src);
    assert_problem(
        &p,
        src,
        ProblemKind::Empty,
        &["no particles"],
        "\"ghost\"",
        0,
    );
    assert_help(&p, "[[particle]]");
}

// ---------------------------------------------------------------- not text

#[test]
fn invalid_utf8_is_not_text() {
    let mut bytes = b"name = \"x\"\n[[particle]]\nname = \"".to_vec();
    bytes.extend_from_slice(&[0xFF, 0xFE]);
    bytes.extend_from_slice(b"\"\nposition = [0.0, 0.0]\n");
    let e = Creature::from_toml_bytes(&bytes).expect_err("not text");
    assert_eq!(e.problems.len(), 1);
    let p = &e.problems[0];
    assert_eq!(p.kind, ProblemKind::NotText);
    assert!(p.message.contains("0xFF"), "{}", p.message);
    let lossy = String::from_utf8_lossy(&bytes);
    assert_eq!(p.line_column(&lossy), Some(place(&lossy, "\u{FFFD}")));
    assert_help(&p.clone(), "text file");
}

#[test]
fn nul_bytes_are_not_text() {
    let bytes = b"name = \"x\"\n\0\0\0\0";
    let e = Creature::from_toml_bytes(bytes).expect_err("binary");
    let p = &e.problems[0];
    assert_eq!(p.kind, ProblemKind::NotText);
    assert!(p.message.contains("NUL"), "{}", p.message);
    assert_eq!(p.line_column("name = \"x\"\n\0\0\0\0"), Some((2, 1)));
}

#[test]
fn text_bytes_are_read_like_text() {
    let c = Creature::from_toml_bytes(BASE.as_bytes()).expect("valid");
    assert_eq!(c.particles().len(), 3);
}

// ---------------------------------------------------------------- several problems

#[test]
fn several_problems_are_all_reported_in_file_order() {
    let src = with(
        "[world]\nfriction = 7.0\n\n[[particle]]\nname = \"d\"\nposition = [2.0, 0.0]\nmass = -1.0\n\n[[bone]]\nbetween = [\"a\", \"ghost\"]\n\n[[spring]]\nbetween = [\"b\", \"b\"]\nstiffness = -4.0\n\n[[joint]]\nparticles = [\"a\", \"b\", \"c\"]\nmin_angle = 50.0\nmax_angle = 10.0\n\n[[claw]]\nparticle = \"nobody\"\n",
    );
    let e = refuse(&src);
    let got: Vec<(ProblemKind, usize)> = e
        .problems
        .iter()
        .map(|p| (p.kind, p.line_column(&src).expect("a place").0))
        .collect();
    let want = vec![
        (ProblemKind::OutOfRange, line_nth(&src, "friction = 7.0", 0)),
        (
            ProblemKind::NonPositiveMass,
            line_nth(&src, "mass = -1.0", 0),
        ),
        (ProblemKind::UnknownParticle, line_nth(&src, "\"ghost\"", 0)),
        (
            ProblemKind::SelfReference,
            line_nth(&src, "[\"b\", \"b\"]", 0),
        ),
        (
            ProblemKind::OutOfRange,
            line_nth(&src, "stiffness = -4.0", 0),
        ),
        (
            ProblemKind::JointRange,
            line_nth(&src, "min_angle = 50.0", 0),
        ),
        (
            ProblemKind::UnknownParticle,
            line_nth(&src, "\"nobody\"", 0),
        ),
    ];
    assert_eq!(got, want, "{:#?}", e.problems);
    // The error's own message summarises the first and counts the rest.
    assert!(e.to_string().contains("and 6 more problems"), "{e}");
}

// ---------------------------------------------------------------- valid creatures

#[test]
fn one_particle_without_actuators_is_valid_with_no_opcodes() {
    let src = "name = \"pebble\"\n\n[[particle]]\nname = \"p\"\nposition = [0.0, 1.0]\n";
    let c = Creature::from_toml(src).expect("valid");
    assert_eq!(c.name(), "pebble");
    assert_eq!(c.particles().len(), 1);
    assert_eq!(c.particles()[0].mass, 1.0);
    assert_eq!(c.opcode_count(), 0);
}

#[test]
fn default_names_of_springs_torsion_springs_and_claws() {
    let src = with(
        "[[spring]]\nbetween = [\"a\", \"c\"]\nstiffness = 1.0\n\n[[torsion_spring]]\nparticles = [\"a\", \"b\", \"c\"]\nstiffness = 1.0\n\n[[claw]]\nparticle = \"b\"\n",
    );
    let c = Creature::from_toml(&src).expect("valid");
    assert_eq!(c.springs()[0].name, "a-c");
    assert_eq!(c.torsion_springs()[0].name, "b");
    assert_eq!(c.claws()[0].name, "b");
    assert_eq!(c.opcode_count(), 3 + 3 + 2);
}

#[test]
fn every_example_creature_parses() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/creatures");
    let mut seen = 0;
    for entry in std::fs::read_dir(dir).expect("examples/creatures exists") {
        let path = entry.expect("readable entry").path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        let text = std::fs::read_to_string(&path).expect("readable example");
        if let Err(e) = Creature::from_toml(&text) {
            panic!("{} is refused: {:#?}", path.display(), e.problems);
        }
        seen += 1;
    }
    assert!(seen >= 1, "no example creatures found in {dir}");
}

// ---------------------------------------------------------------- programs

/// The program error for a text that must be refused.
fn bad_program(text: &str) -> sinew_core::ProgramError {
    match Program::from_json(text) {
        Ok(p) => panic!("accepted a bad program {p:?} from {text:?}"),
        Err(e) => e,
    }
}

#[test]
fn negative_opcode() {
    let text = "{\"opcodes\": [1,\n  -2, 3]}";
    let e = bad_program(text);
    assert!(e.message.contains("op-code -2"), "{e}");
    assert_eq!(e.line, 2);
    assert!(e.column >= place(text, "-2").1, "{e}");
    assert!(
        e.help
            .as_deref()
            .is_some_and(|h| h.contains("whole numbers from 0"))
    );
}

#[test]
fn fractional_opcode() {
    let e = bad_program("{\"opcodes\": [1.5]}");
    assert!(
        e.message.contains("1.5") && e.message.contains("whole number"),
        "{e}"
    );
    assert_eq!(e.line, 1);
}

#[test]
fn opcode_too_large_for_u32() {
    let e = bad_program("{\"opcodes\": [0, 4294967296]}");
    assert!(e.message.contains("4294967296"), "{e}");
    assert!(e.help.as_deref().is_some_and(|h| h.contains("4294967295")));
    // The largest u32 itself is a (nothing) op-code and is accepted.
    let p = Program::from_json("{\"opcodes\": [4294967295]}").expect("u32::MAX is fine");
    assert_eq!(p.opcodes, vec![u32::MAX]);
}

#[test]
fn opcode_of_the_wrong_type() {
    for (text, shown) in [
        ("{\"opcodes\": [\"3\"]}", "\"3\""),
        ("{\"opcodes\": [true]}", "true"),
        ("{\"opcodes\": [null]}", "null"),
    ] {
        let e = bad_program(text);
        assert!(
            e.message.contains(&format!("op-code {shown}")),
            "{text}: {e}"
        );
    }
}

#[test]
fn opcodes_that_are_not_a_list() {
    let e = bad_program("{\"opcodes\": 7}");
    assert!(e.message.contains("`opcodes` must be a list"), "{e}");
}

#[test]
fn loop_that_is_not_a_boolean() {
    let e = bad_program("{\"opcodes\": [1], \"loop\": \"yes\"}");
    assert!(e.message.contains("`loop` must be true or false"), "{e}");
}

#[test]
fn program_that_is_not_json() {
    let text = "opcodes: [1, 2, 3]\n";
    let e = bad_program(text);
    assert!(e.message.contains("not valid JSON"), "{e}");
    assert_eq!((e.line, e.column), (1, 1));
    assert!(
        e.help
            .as_deref()
            .is_some_and(|h| h.contains("{\"opcodes\""))
    );
}

#[test]
fn empty_program_file() {
    let e = bad_program("");
    assert!(e.message.contains("not valid JSON"), "{e}");
    assert!(e.line >= 1 && e.column >= 1, "{e}");
}

#[test]
fn bare_list_is_not_a_program() {
    for text in ["[1, 2, 3]", "[[1, 2], true]"] {
        let e = bad_program(text);
        assert!(e.message.contains("must be a JSON object"), "{text}: {e}");
        assert!(e.help.as_deref().is_some_and(|h| h.contains("\"opcodes\"")));
    }
}

#[test]
fn unknown_missing_and_repeated_program_keys() {
    let e = bad_program("{\"opcodes\": [1], \"looped\": true}");
    assert!(e.message.contains("unknown key `looped`"), "{e}");
    let e = bad_program("{\"loop\": false}");
    assert!(e.message.contains("missing required key `opcodes`"), "{e}");
    let e = bad_program("{\"opcodes\": [1], \"opcodes\": [2]}");
    assert!(e.message.contains("duplicate key `opcodes`"), "{e}");
}

#[test]
fn trailing_text_after_a_program() {
    let e = bad_program("{\"opcodes\": [1]}\n{\"opcodes\": [2]}");
    assert!(e.message.contains("trailing"), "{e}");
    assert_eq!(e.line, 2);
}

// ---------------------------------------------------------------- docs/creature-format.md

/// The text of docs/creature-format.md.
fn format_doc() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/creature-format.md");
    std::fs::read_to_string(path).expect("docs/creature-format.md exists")
}

/// Every ```toml block of the format doc.
fn doc_toml_blocks() -> Vec<String> {
    let doc = format_doc();
    let mut blocks = Vec::new();
    let mut rest = doc.as_str();
    while let Some(start) = rest.find("```toml\n") {
        let body = &rest[start + "```toml\n".len()..];
        let end = body.find("```").expect("a closed code block");
        blocks.push(body[..end].to_owned());
        rest = &body[end..];
    }
    blocks
}

#[test]
fn every_documented_example_is_valid() {
    let blocks = doc_toml_blocks();
    assert!(blocks.len() >= 2, "the doc should have its examples");
    for b in &blocks {
        if let Err(e) = Creature::from_toml(b) {
            panic!("documented example refused: {:#?}\n{b}", e.problems);
        }
    }
}

#[test]
fn the_complete_example_matches_its_annotations() {
    let c = Creature::from_toml(&doc_toml_blocks()[0]).expect("valid");
    assert_eq!(c.name(), "hopper");
    assert_eq!(c.opcode_count(), 8);
    assert_eq!(c.springs()[0].name, "leg");
    assert_eq!(c.torsion_springs()[0].name, "waist");
    assert_eq!(c.claws()[0].name, "toe");
    assert_eq!(c.world().segments.len(), 2);
    let deg = |r: f64| (r.to_degrees() * 10.0).round() / 10.0;
    let ps = c.particles();
    let j = c.joints()[0].particles;
    let knee =
        sinew_core::creature::bend_angle(ps[j[0]].position, ps[j[1]].position, ps[j[2]].position);
    assert_eq!(deg(knee), 67.4);
    assert_eq!(deg(c.torsion_springs()[0].rest_angle), -97.1);
    // The one-particle example has no op-codes.
    let pebble = Creature::from_toml(&doc_toml_blocks()[1]).expect("valid");
    assert_eq!(pebble.opcode_count(), 0);
}

#[test]
fn the_complete_example_has_every_key_but_those_of_senses_and_terrain() {
    let doc = format_doc();
    let example = &doc_toml_blocks()[0];
    let senses = doc.find("## `[senses]`").expect("the senses section");
    let terrain = doc
        .find("## `[[world.terrain]]`")
        .expect("the terrain section");
    let after_terrain = doc[terrain + 3..]
        .find("\n## ")
        .map_or(doc.len(), |i| terrain + 3 + i);
    let senses_end = doc[senses + 3..]
        .find("\n## ")
        .map_or(doc.len(), |i| senses + 3 + i);
    let mut missing = Vec::new();
    for (at, _) in doc.match_indices("\n| `") {
        let in_own_section =
            (senses..senses_end).contains(&at) || (terrain..after_terrain).contains(&at);
        let key: String = doc[at + 4..]
            .chars()
            .take_while(|c| c.is_ascii_lowercase() || *c == '_')
            .collect();
        let is_key_row = doc[at + 4 + key.len()..].starts_with('`');
        if key.is_empty() || !is_key_row || in_own_section {
            continue;
        }
        // A key is a `key = ...` line, or a list of tables (`[[world.segment]]`).
        let written = example.lines().any(|l| {
            let l = l.trim_start();
            l.starts_with(&format!("{key} =")) || l.starts_with(&format!("[[world.{key}]]"))
        });
        if !written {
            missing.push(key);
        }
    }
    missing.sort();
    missing.dedup();
    // `[world] terrain` is the terrain section's own; the bend-angle table's
    // `c` is a particle of a worked example, not a key.
    missing.retain(|k| k != "terrain" && k != "c");
    assert!(
        missing.is_empty(),
        "keys missing from the complete example: {missing:?}"
    );
}

#[test]
fn the_documented_bend_angles_hold() {
    use sinew_core::Vec2;
    let a = Vec2::new(0.0, 0.0);
    let b = Vec2::new(1.0, 0.0);
    for (c, want) in [
        ((2.0, 0.0), 0.0),
        ((1.0, 1.0), 90.0),
        ((1.0, -1.0), -90.0),
        ((2.0, 1.0), 45.0),
        ((0.0, 0.0), 180.0),
    ] {
        let got = sinew_core::creature::bend_angle(a, b, Vec2::new(c.0, c.1)).to_degrees();
        assert!(
            (got - want).abs() < 1e-9,
            "c = {c:?}: {got} instead of {want}"
        );
    }
}

#[test]
fn documented_default_torsion_angles_and_name_clashes() {
    let src = with(
        "[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 1.0\n\n[[spring]]\nbetween = [\"a\", \"b\"]\nstiffness = 1.0\n\n[[torsion_spring]]\nparticles = [\"a\", \"b\", \"c\"]\nstiffness = 1.0\n",
    );
    let c = Creature::from_toml(&src).expect("valid");
    assert_eq!(c.springs()[0].name, "a-b");
    assert_eq!(c.springs()[1].name, "a-b#2");
    // a → b → c turns left by 90°: defaults are 45° and 135°.
    let t = &c.torsion_springs()[0];
    assert!((t.rest_angle.to_degrees() - 90.0).abs() < 1e-9);
    assert!((t.contracted_angle.to_degrees() - 45.0).abs() < 1e-9);
    assert!((t.stretched_angle.to_degrees() - 135.0).abs() < 1e-9);
    // Near 180° the default stretched angle is clamped, not wrapped.
    let src = with(
        "[[particle]]\nname = \"d\"\nposition = [0.1, 0.05]\n\n[[torsion_spring]]\nparticles = [\"a\", \"b\", \"d\"]\nstiffness = 1.0\n",
    );
    let t = Creature::from_toml(&src).expect("valid").torsion_springs()[0].clone();
    assert!(
        t.rest_angle.to_degrees() > 150.0,
        "{}",
        t.rest_angle.to_degrees()
    );
    assert_eq!(t.stretched_angle, core::f64::consts::PI);
}

#[test]
fn the_documented_error_messages_are_the_real_ones() {
    let doc = format_doc().replace("\\`", "`");
    let base = "name = \"worm\"\n[[particle]]\nname = \"tail\"\nposition = [0.0, 0.0]\n[[particle]]\nname = \"head\"\nposition = [0.5, 0.0]\n[[particle]]\nname = \"top\"\nposition = [0.5, 0.5]\n";
    let cases = [
        "[[spring]]\nbetween = [\"tail\", \"head\"]\nstiffness = = 3\n",
        "[[spring]]\nbetween = [\"tail\", \"head\"]\nstifness = 3\n",
        "[[particle]]\nname = \"foot\"\n",
        "[[particle]]\nname = \"foot\"\nposition = [1.0, 0.0]\nmass = \"heavy\"\n",
        "[[particle]]\nname = \"head\"\nposition = [1.0, 0.0]\n",
        "[[bone]]\nbetween = [\"tail\", \"haed\"]\n",
        "[[bone]]\nbetween = [\"tail\", \"tail\"]\n",
        "[[particle]]\nname = \"twin\"\nposition = [0.5, 0.0]\n[[bone]]\nbetween = [\"head\", \"twin\"]\n",
        "[[particle]]\nname = \"foot\"\nposition = [1.0, 0.0]\nmass = 0\n",
        "[[particle]]\nname = \"foot\"\nposition = [nan, 0.0]\n",
        "[[spring]]\nbetween = [\"tail\", \"head\"]\nstiffness = -5.0\n",
        "[[joint]]\nparticles = [\"tail\", \"head\", \"top\"]\nmin_angle = 20.0\nmax_angle = -20.0\n",
        "[[joint]]\nparticles = [\"tail\", \"head\"]\nmin_angle = -20.0\nmax_angle = 20.0\n",
        "[[particle]]\nname = \"foot\"\nposition = [1.0, 2.0, 3.0]\n",
        "[world]\nfriction = 1.5\n",
        "[[claw]]\nparticle = \"tail\"\n[[claw]]\nparticle = \"tail\"\n",
        "[[world.segment]]\nfrom = [1.0, 0.0]\nto = [1.0, 0.0]\n",
        "[simulation]\nphysics_hz = 0\n",
        "[[simulation]]\nphysics_hz = 10\n",
        "[foo]\n",
    ];
    let mut problems: Vec<Problem> = cases
        .iter()
        .flat_map(|c| refuse(&format!("{base}{c}")).problems)
        .collect();
    problems.extend(
        refuse("name = \"\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.0]\n").problems,
    );
    problems.extend(refuse("name = \"x\"\n").problems);
    problems.extend(refuse("name = \"x\"\nname = \"y\"\n").problems);
    problems.extend(
        Creature::from_toml_bytes(b"name = \xff")
            .expect_err("not text")
            .problems,
    );
    for p in &problems {
        assert!(
            doc.contains(&format!("| {} |", p.message)),
            "the error table should show the message {:?}",
            p.message
        );
        if let Some(h) = &p.help {
            assert!(
                doc.contains(&format!("| {h} |")),
                "the error table should show the hint {h:?}"
            );
        }
    }
}

// ---------------------------------------------------------------- terrain size

/// `BASE` with `n` stairs features of 1,000 steps each (2,000 corners
/// each), one a metre from 10 m on, clear of the particles.
fn with_stairs(n: usize) -> String {
    let mut rest = String::new();
    for i in 0..n {
        rest.push_str(&format!(
            "[[world.terrain]]\nkind = \"stairs\"\nat = {}.0\nstep_height = 0.01\nstep_depth = 0.001\ncount = 1000\n",
            10 + i
        ));
    }
    with(&rest)
}

#[test]
fn a_terrain_of_more_corners_than_allowed_is_refused_at_its_first_feature() {
    // 51 × 2,000 = 102,000 corners, over the 100,000 allowed; 50 are exactly that many.
    assert!(Creature::from_toml(&with_stairs(50)).is_ok());
    let src = with_stairs(51);
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["the terrain has 102000 corners, more than the 100000 allowed"],
        "[[world.terrain]]",
        0,
    );
    assert_help(&p, "fewer steps");
}

#[test]
fn rough_ground_counts_one_corner_more_than_its_intervals() {
    // 100 m at 1 mm: 100,000 intervals, the most one feature may have, and
    // 100,001 corners, one more than a terrain may have.
    let rough = |length: f64| {
        with(&format!(
            "[[world.terrain]]\nkind = \"rough\"\nat = 10.0\nlength = {length:?}\namplitude = 0.01\nspacing = 0.001\n"
        ))
    };
    assert!(Creature::from_toml(&rough(99.999)).is_ok());
    let src = rough(100.0);
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["the terrain has 100001 corners"],
        "[[world.terrain]]",
        0,
    );
}

#[test]
fn ledges_are_read_with_their_keys_and_defaults() {
    use sinew_core::terrain::{Terrain, TerrainFeature};
    let terrain = Terrain::from_toml(
        "[[terrain]]\nkind = \"ledges\"\nat = 1.5\nlength = 4.0\nseed = 4\n\
         [[terrain]]\nkind = \"ledges\"\nat = 6.0\nlength = 2.0\nwidth = 0.2\nstep_height = 0.02\nheight = 0.1\n",
        "ledges",
    )
    .expect("valid ledges");
    assert_eq!(
        terrain.features,
        [
            TerrainFeature::Ledges {
                at: 1.5,
                length: 4.0,
                width: 0.3,
                step_height: 0.05,
                height: 3.0 * 0.05,
                seed: 4,
            },
            TerrainFeature::Ledges {
                at: 6.0,
                length: 2.0,
                width: 0.2,
                step_height: 0.02,
                height: 0.1,
                seed: 1,
            },
        ]
    );
}

#[test]
fn ledges_too_narrow_for_their_length_are_refused() {
    let ledges = |width: &str| {
        with(&format!(
            "[[world.terrain]]\nkind = \"ledges\"\nat = 10.0\nlength = 100.0\nwidth = {width}\n"
        ))
    };
    // At least width / 2 each: 2 × 100 / 0.004 + 1 = 50,001 ledges may need 100,004 corners.
    assert!(Creature::from_toml(&ledges("0.01")).is_ok());
    let src = ledges("0.004");
    let p = only(&src);
    assert_problem(
        &p,
        &src,
        ProblemKind::OutOfRange,
        &["ledges 100 m long and as narrow as 0.002 m may need more than 100000 corners"],
        "[[world.terrain]]",
        0,
    );
    assert_help(&p, "larger `width`");
}

#[test]
fn the_format_page_documents_every_key_of_the_schema_with_its_default() {
    use sinew_core::creature::{KeyDefault, KeyType, SCHEMA, TableForm};
    let doc = format_doc();
    let section = |heading: &str| -> &str {
        let start = doc
            .find(&format!("\n## {heading}\n"))
            .unwrap_or_else(|| panic!("no section {heading}"));
        let end = doc[start + 4..]
            .find("\n## ")
            .map_or(doc.len(), |i| start + 4 + i);
        &doc[start..end]
    };
    let mut problems = Vec::new();
    for table in SCHEMA.tables {
        let heading = match table.form {
            TableForm::Top => "Top level".to_owned(),
            TableForm::Single => format!("`[{}]`", table.path),
            TableForm::List => format!("`[[{}]]`", table.path),
        };
        let text = section(&heading);
        for key in table.keys {
            if matches!(key.kind, KeyType::Table | KeyType::Tables) {
                continue;
            }
            let Some(row) = text
                .lines()
                .find(|l| l.starts_with(&format!("| `{}`", key.key)))
            else {
                // A terrain feature's `kind` and `at` are in the kinds' table.
                if table.path != "world.terrain" {
                    problems.push(format!("{heading}: no row for `{}`", key.key));
                }
                continue;
            };
            let default = match key.default {
                KeyDefault::Number(v) if key.kind == KeyType::Integer => format!("`{v:.0}`"),
                KeyDefault::Number(v) => format!("`{v:?}`"),
                KeyDefault::Point([x, y]) => format!("`[{x:?}, {y:?}]`"),
                KeyDefault::Bool(b) => format!("`{b}`"),
                _ => continue,
            };
            if !row.contains(&default) {
                problems.push(format!(
                    "{heading} `{}`: the default {default} is not in its row",
                    key.key
                ));
            }
        }
    }
    let terrain = section("`[[world.terrain]]`");
    for kind in SCHEMA.terrain_kinds {
        let row = terrain
            .lines()
            .find(|l| l.starts_with(&format!("| `{}` |", kind.kind)))
            .unwrap_or_else(|| panic!("no row for the terrain kind {}", kind.kind));
        for key in kind.keys {
            if !row.contains(&format!("`{}`", key.key)) {
                problems.push(format!(
                    "terrain {}: `{}` is not in its row",
                    kind.kind, key.key
                ));
            }
            if let KeyDefault::Number(v) = key.default {
                if !row.contains(&format!("default {v}")) {
                    problems.push(format!(
                        "terrain {} `{}`: not `default {v}`",
                        kind.kind, key.key
                    ));
                }
            }
        }
    }
    assert!(
        problems.is_empty(),
        "docs/creature-format.md and the schema disagree:\n{}",
        problems.join("\n")
    );
}
