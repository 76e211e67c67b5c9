//! A run's scoring, motion measures and loop closure as text: shared by `evolve`, `run` and `runs show`.

use sinew_core::{Closure, Limit, Motion};
use sinew_evolve::EvolveSettings;

/// One line saying how a task scores: `upright gate 60°, effort 0, no speed target`.
pub fn describe(settings: &EvolveSettings) -> String {
    let s = settings.scoring();
    let gate = match s.max_tilt {
        Limit::Off => "no upright gate".to_owned(),
        Limit::At(d) => format!("upright gate {d}°"),
    };
    let froude = match s.max_froude {
        Limit::Off => String::new(),
        Limit::At(f) => format!(", Froude limit {f}"),
    };
    let flight = if settings.task == sinew_core::TaskKind::Walk && !s.count_flight {
        ", flight not counted"
    } else {
        ""
    };
    let speed = match s.target_speed {
        Some(v) => format!("speed target {v} m/s"),
        None => "no speed target".to_owned(),
    };
    let grounds = match settings.terrains.as_slice() {
        [] => String::new(),
        [one] => format!(", on terrain {}", one.name),
        many => format!(
            ", on terrains {} ({} fitness)",
            many.iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            settings.terrain_score.name()
        ),
    };
    format!(
        "{gate}{froude}{flight}, effort {}, {speed}{grounds}",
        s.effort
    )
}

/// The motion measures as indented lines of text.
pub fn motion_text(m: &Motion) -> String {
    let optional = |v: Option<f64>, digits: usize| match v {
        Some(v) => format!("{v:.digits$}"),
        None => "-".to_owned(),
    };
    format!(
        "  max tilt {:.1}°, turns {:+.3}, airborne {:.0} %, peak rise {:.4} m\n  speed {:.4} m/s = {:.3} body lengths/s, Froude {}\n  muscle work {:.3} J, cost of transport {}, peak muscle force {} × body weight\n  persistence {} (pace after the first quarter over the pace in it), height low {}, mean over the second half {} (of the starting height)\n",
        m.max_tilt_deg,
        m.turns,
        100.0 * m.airborne_share,
        m.peak_rise,
        m.speed,
        m.body_lengths_per_second,
        optional(m.froude, 3),
        m.muscle_work,
        optional(m.cost_of_transport, 3),
        optional(m.peak_muscle_force, 2),
        optional(m.persistence, 2),
        optional(m.height_low, 2),
        optional(m.height_mean, 2),
    )
}

/// The loop closure as an indented line of text (empty for a program played once).
pub fn closure_text(c: Option<&Closure>, looped: bool) -> String {
    match c {
        _ if !looped => String::new(),
        None => "  loop closure: none (the run stopped early, or is shorter than a whole span of program periods)\n".to_owned(),
        Some(c) => format!(
            "  loop closure over the last {:.2} s: shape error {:.3}, height change {:+.3} (body sizes), pace {:+.4} m/s, posture {} of the resting height\n",
            c.span_seconds,
            c.shape_error,
            c.height_change,
            c.advance / c.span_seconds,
            c.posture.map_or_else(|| "-".to_owned(), |p| format!("{p:.2}")),
        ),
    }
}
