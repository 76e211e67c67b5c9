//! The grounds of a run: the creature on each of its terrains, and the rule that turns their fitness into one.

use sinew_core::{Creature, Evaluator, Task};

use crate::error::EvolveError;
use crate::evaluate::evaluate_with;
use crate::settings::{EvolveSettings, TerrainScore};

/// The creature on every ground a run evaluates on, in order, with the
/// rule ([`TerrainScore`]) that combines a program's fitness over them.
/// Without terrains it is the creature alone, evaluated exactly as before.
#[derive(Clone, Debug)]
pub struct Grounds {
    creatures: Vec<Creature>,
    names: Vec<String>,
    score: TerrainScore,
    /// One evaluator per creature, kept for the run: every generation's
    /// workers clone it (see `evaluate_with`).
    evaluators: Vec<Evaluator>,
}

impl PartialEq for Grounds {
    /// Equal grounds: the same creatures, names and rule (the evaluators
    /// are made from the creatures).
    fn eq(&self, other: &Self) -> bool {
        self.creatures == other.creatures && self.names == other.names && self.score == other.score
    }
}

impl Grounds {
    /// The grounds of `settings` for `creature`: one per entry of
    /// `settings.terrains`, or the creature's own world if there are none;
    /// on each, the creature as the run plays it
    /// ([`EvolveSettings::run_creature`]: the settings' muscles).
    ///
    /// # Errors
    /// [`EvolveError::Terrain`] if a terrain is invalid or the creature
    /// would start inside it; [`EvolveError::Creature`] for muscles out of range.
    pub fn new(creature: &Creature, settings: &EvolveSettings) -> Result<Self, EvolveError> {
        let creature = &settings.run_creature(creature)?;
        if settings.terrains.is_empty() {
            return Ok(Self::single(creature.clone()));
        }
        let mut creatures = Vec::with_capacity(settings.terrains.len());
        let mut names = Vec::with_capacity(settings.terrains.len());
        for spec in &settings.terrains {
            let problem = |e: sinew_core::CreatureError| EvolveError::Terrain {
                name: spec.name.clone(),
                message: e.to_string(),
            };
            let terrain = spec.terrain().map_err(problem)?;
            creatures.push(creature.with_terrain(&terrain).map_err(problem)?);
            names.push(spec.name.clone());
        }
        Ok(Self {
            evaluators: creatures.iter().map(Evaluator::new).collect(),
            creatures,
            names,
            score: settings.terrain_score,
        })
    }

    /// The creature on its own world only.
    #[must_use]
    pub fn single(creature: Creature) -> Self {
        Self {
            evaluators: vec![Evaluator::new(&creature)],
            creatures: vec![creature],
            names: vec!["own".to_owned()],
            score: TerrainScore::Mean,
        }
    }

    /// The creature on each ground, in order.
    #[must_use]
    pub fn creatures(&self) -> &[Creature] {
        &self.creatures
    }

    /// Each ground's name, in order (`own` for the creature's own world).
    #[must_use]
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// One fitness per program from one list per ground (each in program
    /// order): the mean (summed in ground order) or the minimum. With one
    /// ground, that ground's list unchanged.
    #[must_use]
    pub fn combine(&self, per_ground: &[Vec<f64>]) -> Vec<f64> {
        let Some(first) = per_ground.first() else {
            return Vec::new();
        };
        if per_ground.len() == 1 {
            return first.clone();
        }
        (0..first.len())
            .map(|i| {
                let values = per_ground.iter().map(|g| g[i]);
                match self.score {
                    TerrainScore::Mean => values.sum::<f64>() / per_ground.len() as f64,
                    TerrainScore::Min => values.fold(f64::INFINITY, f64::min),
                }
            })
            .collect()
    }

    /// The fitness of each program, in order, over every ground, on `pool`.
    #[must_use]
    pub fn evaluate(
        &self,
        pool: &rayon::ThreadPool,
        task: &dyn Task,
        programs: &[Vec<u32>],
    ) -> Vec<f64> {
        let per_ground: Vec<Vec<f64>> = self
            .evaluators
            .iter()
            .map(|e| evaluate_with(pool, e, task, programs))
            .collect();
        self.combine(&per_ground)
    }
}

#[cfg(test)]
mod tests {
    use super::Grounds;
    use crate::settings::{EvolveSettings, TerrainScore, TerrainSpec};
    use sinew_core::Creature;

    const CREATURE: &str = "name = \"dot\"\n[[particle]]\nname = \"a\"\nposition = [0.0, 0.1]\n";

    fn grounds(score: TerrainScore, terrains: Vec<TerrainSpec>) -> Grounds {
        let creature = Creature::from_toml(CREATURE).expect("valid");
        let settings = EvolveSettings {
            terrains,
            terrain_score: score,
            ..EvolveSettings::default()
        };
        Grounds::new(&creature, &settings).expect("valid grounds")
    }

    #[test]
    fn mean_and_min_combine_in_ground_order() {
        let step = TerrainSpec {
            name: "step".to_owned(),
            toml: "[[terrain]]\nkind = \"step\"\nat = 1.0\nheight = 0.1\n".to_owned(),
        };
        let two = vec![TerrainSpec::flat(), step];
        let mean = grounds(TerrainScore::Mean, two.clone());
        assert_eq!(mean.creatures().len(), 2);
        assert_eq!(mean.names(), ["flat", "step"]);
        let per = vec![vec![1.0, 4.0, f64::NEG_INFINITY], vec![3.0, -2.0, 5.0]];
        assert_eq!(mean.combine(&per), vec![2.0, 1.0, f64::NEG_INFINITY]);
        let min = grounds(TerrainScore::Min, two);
        assert_eq!(min.combine(&per), vec![1.0, -2.0, f64::NEG_INFINITY]);
        let own = grounds(TerrainScore::Min, Vec::new());
        assert_eq!(own.combine(&per[..1]), per[0]);
    }

    #[test]
    fn a_creature_inside_a_terrain_is_refused_with_the_terrain_named() {
        let creature = Creature::from_toml(CREATURE).expect("valid");
        let settings = EvolveSettings {
            terrains: vec![TerrainSpec {
                name: "wall".to_owned(),
                toml: "[[terrain]]\nkind = \"wall\"\nat = -0.1\nheight = 1.0\nthickness = 0.5\n"
                    .to_owned(),
            }],
            ..EvolveSettings::default()
        };
        let e = Grounds::new(&creature, &settings).expect_err("inside the wall");
        assert!(e.to_string().contains("wall"), "{e}");
        assert!(e.to_string().contains("starts inside"), "{e}");
    }
}
