//! `bernstein compare`'s options, and the files they ask for: the curves as CSV, the
//! figure as PNG or SVG; with `--robot` (and `--tip`, `--lock`, `--q0`, an arm preset by
//! `--preset arm-…`) the comparison runs on an arm from a robot description.

use std::path::PathBuf;
use std::sync::Arc;

use clap::{ArgMatches, Args, FromArgMatches, ValueEnum};

use super::CompareOutcome;
use crate::experiments::arm::{self, RobotOptions};
use crate::experiments::cli::usage;
use crate::experiments::{OutputFile, OutputPath};
use crate::sim::error::grouped;
use crate::sim::paper::compare::{self, CompareSettings, Count, Learner};
use crate::sim::paper::ilc::MAX_TRIALS;
use crate::sim::paper::reward::{
    DEFAULT_FINAL_FRACTION, MAX_BASIS, MAX_ROLLOUTS_PER_UPDATE, MIN_BASIS, MIN_ROLLOUTS_PER_UPDATE,
    Schedule, SearchSettings,
};
use crate::sim::tools::shard::{Shard, parse_shard};

/// What draws the comparison's figure (`--png`, `--svg`). The figures belong to a layer
/// above this one, which implements this for [`CompareOutcome`] (`crate::figures`, with
/// feature `app`): a build with that feature and without the figure does not compile. A
/// build without the feature draws no figures, and the options say so.
pub trait CompareFigure {
    /// The figure as an SVG document.
    fn figure_svg(&self) -> String;
    /// An SVG document rasterised to PNG bytes.
    fn figure_png(svg: &str) -> Result<Vec<u8>, String>;
}

/// The exploration's schedule on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScheduleKind {
    /// σ ← λ σ after every update: λ = `--decay`, or by default the λ at which σ reaches
    /// `--final-sigma` × σ0 at the last update the budget allows.
    Decay,
    /// σ from the weighted spread of the elite perturbations, kept above `--decay` × σ0
    /// (default 0.1).
    Adapt,
}

/// What the reward learners' curves count, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CountKind {
    /// Every rollout executed, the mean policy's evaluations included.
    All,
    /// The perturbed rollouts only (K an update; CMA-ES's λ), as PI² papers count.
    Perturbed,
}

/// The learners' keys, for the messages.
const KEYS: &str = "ilc, cmaes, pi2, pibb, model";

/// Parses `ilc,cmaes,pi2,pibb,model` (any of them, in any order).
pub(super) fn parse_learners(s: &str) -> Result<LearnerList, String> {
    let mut out = Vec::new();
    if s.trim().is_empty() {
        return Err(format!("no learner given: expected some of {KEYS}"));
    }
    for k in s.split(',').map(str::trim) {
        if k.is_empty() {
            return Err(format!(
                "`{s}`: an empty learner name (a comma too many); expected some of {KEYS}"
            ));
        }
        let l = Learner::parse(k)
            .ok_or_else(|| format!("`{k}` is not a learner: expected one of {KEYS}"))?;
        if !out.contains(&l) {
            out.push(l);
        }
    }
    Ok(LearnerList(out))
}

/// A list of learners (a newtype: clap reads `Vec<T>` as repeated values).
#[derive(Debug, Clone, PartialEq)]
pub struct LearnerList(pub Vec<Learner>);

/// The adapted exploration's default floor [σ0].
pub const DEFAULT_ADAPT_FLOOR: f64 = 0.1;

/// Options of `bernstein compare`.
#[derive(Debug, Args, Clone)]
pub struct CompareCli {
    /// The learners, comma-separated: ilc (the paper's, no reward), cmaes (CMA-ES, reward
    /// per rollout), pi2 (reward per time step), pibb (reward per rollout), model
    /// (computed torque, no trials; the planar arm's only, left out by default with
    /// --robot).
    #[arg(long, value_parser = parse_learners, default_value = "ilc,cmaes,pi2,pibb,model")]
    pub learners: LearnerList,
    /// Rollouts each learner may execute on the arm, per seed (≤ [`MAX_TRIALS`]).
    #[arg(long, default_value_t = compare::DEFAULT_BUDGET, help = format!(
        "Rollouts each learner may execute on the arm, per seed (≤ {})", grouped(MAX_TRIALS)))]
    pub budget: usize,
    /// Seeds: the median and quartiles are over them (1 ..= [`compare::MAX_SEEDS`]).
    #[arg(long, default_value_t = compare::DEFAULT_SEEDS, help = format!(
        "Seeds: the median and quartiles are over them (1 ..= {})", grouped(compare::MAX_SEEDS)))]
    pub seeds: usize,
    /// The first seed of the reward learners' exploration.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// B, normalised Gaussian basis functions per task axis ([`MIN_BASIS`] ..=
    /// [`MAX_BASIS`]).
    #[arg(long, default_value_t = compare::DEFAULT_BASIS, help = format!(
        "B, normalised Gaussian basis functions per task axis ({MIN_BASIS} ..= {MAX_BASIS})"))]
    pub basis: usize,
    /// K, rollouts per update of the reward learners ([`MIN_ROLLOUTS_PER_UPDATE`] ..=
    /// [`MAX_ROLLOUTS_PER_UPDATE`]).
    #[arg(long, default_value_t = SearchSettings::default().rollouts_per_update, help = format!(
        "K, rollouts per update of the reward learners ({MIN_ROLLOUTS_PER_UPDATE} ..= {})",
        grouped(MAX_ROLLOUTS_PER_UPDATE)))]
    pub rollouts_per_update: usize,
    /// σ0, the initial exploration of every basis weight [N] (CMA-ES's initial step size).
    #[arg(long, default_value_t = SearchSettings::default().sigma0)]
    pub sigma0: f64,
    /// How the exploration of PI² and PI^BB changes from update to update.
    #[arg(long, value_enum, default_value = "decay")]
    pub schedule: ScheduleKind,
    /// λ: σ ← λ σ per update (decay; default: fitted to the budget, see --final-sigma),
    /// or the floor of the adapted σ in units of σ0 (adapt; default 0.1).
    #[arg(long)]
    pub decay: Option<f64>,
    /// The fraction of σ0 the decayed σ reaches at the last update the budget allows,
    /// when --decay is not given (λ = fraction^(1/updates)).
    #[arg(long, value_name = "FRACTION", default_value_t = DEFAULT_FINAL_FRACTION)]
    pub final_sigma: f64,
    /// What the reward learners' curves count: all (every rollout, the mean policy's
    /// evaluations included) or perturbed (K an update, as PI² papers count).
    #[arg(long, value_enum, default_value = "all")]
    pub count: CountKind,
    /// PI² and PI^BB: the best N rollouts of the updates before join each update's
    /// weighting beside its K new ones (not executed again, not counted); 0: none.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub reuse: usize,
    /// Leave out the basis optimum (the weights minimising the closed-loop error, by
    /// Gauss–Newton on rollouts; searched by default, a few per cent of the run).
    #[arg(long)]
    pub no_basis_optimum: bool,
    /// h, the eliteness of the path-integral weights exp(−h · normalised cost).
    #[arg(long, default_value_t = SearchSettings::default().eliteness)]
    pub eliteness: f64,
    /// Run every N-th unit (a learner's seed), from the K-th (K = 1 ..= N); its JSON has
    /// what `bernstein compare-merge` joins into the whole comparison.
    #[arg(long, value_parser = parse_shard, value_name = "K/N")]
    pub shard: Option<Shard>,
    /// The curves as CSV: learner, rollouts, median and quartiles [m].
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The figure (error against rollouts, log–log) as PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// The figure as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// The arm from a robot description instead of the paper's (`bernstein arm`'s options).
    #[command(flatten)]
    pub robot: RobotOptions,
}

/// The command line of `bernstein compare`: its options and, with `--robot`, the arm's
/// settings (the arm preset of `--preset` / `--config`, `--set` and the common options
/// applied to it).
#[derive(Debug, Clone)]
pub struct CompareArgs {
    pub cli: CompareCli,
    pub arm: Option<crate::sim::task::chain::ChainSettings>,
}

impl FromArgMatches for CompareArgs {
    fn from_arg_matches(m: &ArgMatches) -> Result<Self, clap::Error> {
        let mut cli = CompareCli::from_arg_matches(m)?;
        if cli.robot.robot.is_some() && !crate::experiments::cli::given(m, "learners") {
            // On an arm from a file the default leaves computed torque out (the planar
            // arm's contrast); typed, `model` is refused there.
            cli.learners.0.retain(|l| *l != Learner::Model);
        }
        let r = &cli.robot;
        let arm = match &r.robot {
            Some(_) => Some(arm::settings_of(m, r)?),
            None if r.tip.is_some() || r.tip_offset.is_some() => {
                return Err(usage("--tip, --tip-offset: only with --robot NAME|FILE"));
            }
            None if r.lock.is_some() || r.q0.is_some() => {
                return Err(usage("--lock, --q0: only with --robot NAME|FILE"));
            }
            None => None,
        };
        Ok(CompareArgs { cli, arm })
    }

    fn update_from_arg_matches(&mut self, m: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(m)?;
        Ok(())
    }
}

impl Args for CompareArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        CompareCli::augment_args(cmd)
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        CompareCli::augment_args_for_update(cmd)
    }
}

impl CompareArgs {
    /// The comparison's settings, on the arm when one is given.
    pub fn settings(&self) -> CompareSettings {
        CompareSettings {
            arm: self.arm.clone(),
            ..self.cli.settings()
        }
    }
}

impl CompareCli {
    /// The comparison's settings of these options.
    pub fn settings(&self) -> CompareSettings {
        let schedule = match (self.schedule, self.decay) {
            (ScheduleKind::Decay, Some(l)) => Schedule::Decay(l),
            (ScheduleKind::Decay, None) => Schedule::Fitted {
                fraction: self.final_sigma,
            },
            (ScheduleKind::Adapt, floor) => Schedule::Adapt {
                floor: floor.unwrap_or(DEFAULT_ADAPT_FLOOR),
            },
        };
        CompareSettings {
            learners: self.learners.0.clone(),
            budget: self.budget,
            seeds: self.seeds,
            basis: self.basis,
            search: SearchSettings {
                rollouts_per_update: self.rollouts_per_update,
                eliteness: self.eliteness,
                sigma0: self.sigma0,
                schedule,
                seed: self.seed,
                reuse: self.reuse,
            },
            arm: None,
            count: match self.count {
                CountKind::All => Count::All,
                CountKind::Perturbed => Count::Perturbed,
            },
            basis_optimum: !self.no_basis_optimum,
            shard: self.shard,
        }
    }

    /// The files these options ask for (`--csv`, `--png`, `--svg`).
    pub fn files(&self, o: &Arc<CompareOutcome>) -> Result<Vec<OutputFile>, String> {
        let mut files = Vec::new();
        if let Some(path) = &self.csv {
            files.push(OutputFile::bytes(
                OutputPath::File(path.clone()),
                o.csv().into_bytes(),
            ));
        }
        if self.png.is_none() && self.svg.is_none() {
            return Ok(files);
        }
        let (svg, png) = figure(o)?;
        if let Some(path) = &self.png {
            let bytes = png(&svg).map_err(|e| format!("cannot draw the figure: {e}"))?;
            files.push(OutputFile::bytes(OutputPath::File(path.clone()), bytes));
        }
        if let Some(path) = &self.svg {
            files.push(OutputFile::bytes(
                OutputPath::File(path.clone()),
                svg.into_bytes(),
            ));
        }
        Ok(files)
    }
}

/// The figure of `o` as SVG and what rasterises it, drawn by the layer above
/// ([`CompareFigure`]); a build without feature `app` has none.
fn figure(o: &CompareOutcome) -> Result<(String, RasterFn), String> {
    #[cfg(feature = "app")]
    {
        Ok((o.figure_svg(), CompareOutcome::figure_png))
    }
    #[cfg(not(feature = "app"))]
    {
        let _ = o;
        Err("--png and --svg: this build draws no figures (feature `app`)".into())
    }
}

/// An SVG document rasterised to PNG bytes.
type RasterFn = fn(&str) -> Result<Vec<u8>, String>;

#[cfg(test)]
mod tests {
    use super::*;

    fn parsed(argv: &[&str]) -> Result<CompareArgs, clap::Error> {
        let m = CompareArgs::augment_args(clap::Command::new("compare"))
            .try_get_matches_from(std::iter::once("compare").chain(argv.iter().copied()))?;
        CompareArgs::from_arg_matches(&m)
    }

    #[test]
    fn robot_options_give_the_arm_and_leave_computed_torque_out_unless_typed() {
        let a = parsed(&["--robot", "planar3", "--q0", "20,70,80"]).unwrap();
        let arm = a.settings().arm.unwrap();
        assert_eq!(arm.robot.file, "planar3");
        assert_eq!(arm.robot.initial_posture, [20.0, 70.0, 80.0]);
        assert_eq!(
            a.settings().learners,
            [Learner::Ilc, Learner::Cmaes, Learner::Pi2, Learner::Pibb]
        );
        let typed = parsed(&["--robot", "planar3", "--learners", "ilc,model"]).unwrap();
        assert_eq!(typed.settings().learners, [Learner::Ilc, Learner::Model]);
        let planar = parsed(&[]).unwrap().settings();
        assert!(planar.arm.is_none() && planar.learners.contains(&Learner::Model));
        let e = parsed(&["--lock", "wrist"]).unwrap_err().to_string();
        assert!(e.contains("--robot"), "{e}");
    }

    #[test]
    fn the_schedule_is_fitted_to_the_budget_unless_a_decay_is_given() {
        let fitted = parsed(&["--final-sigma", "0.01"]).unwrap().settings();
        assert_eq!(fitted.search.schedule, Schedule::Fitted { fraction: 0.01 });
        let given = parsed(&["--decay", "0.98"]).unwrap().settings();
        assert_eq!(given.search.schedule, Schedule::Decay(0.98));
        let adapt = parsed(&["--schedule", "adapt"]).unwrap().settings();
        assert_eq!(
            adapt.search.schedule,
            Schedule::Adapt {
                floor: DEFAULT_ADAPT_FLOOR
            }
        );
        let p = parsed(&["--count", "perturbed", "--no-basis-optimum"])
            .unwrap()
            .settings();
        assert!(p.count == Count::Perturbed && !p.basis_optimum);
        let d = parsed(&[]).unwrap().settings();
        assert!(d.count == Count::All && d.basis_optimum);
    }

    /// The integer assigned to `name` in the tuning script (`NAME = 101`).
    fn script_value(script: &str, name: &str) -> u64 {
        script
            .lines()
            .find_map(|l| l.strip_prefix(&format!("{name} = ")))
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or_else(|| panic!("scripts/compare-tuning sets no {name}"))
    }

    #[test]
    fn the_tuning_seeds_are_not_the_reported_ones() {
        let script = std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scripts/compare-tuning"
        ))
        .unwrap();
        let tuned = script_value(&script, "TUNING_SEED");
        let tuned = tuned..tuned + script_value(&script, "TUNING_SEEDS");
        // The reported seeds are the command line's defaults, and the script says so.
        let d = parsed(&[]).unwrap().settings();
        let reported = d.search.seed..d.search.seed + d.seeds as u64;
        assert_eq!(script_value(&script, "REPORTED_SEED"), reported.start);
        assert_eq!(script_value(&script, "REPORTED_SEEDS"), d.seeds as u64);
        assert!(!tuned.is_empty() && !reported.is_empty());
        assert!(
            tuned.clone().all(|s| !reported.contains(&s)),
            "{tuned:?} {reported:?}"
        );
        // Every run of the script is on the tuning seeds.
        assert!(script.contains(r#""--seed", str(TUNING_SEED), "--seeds", str(TUNING_SEEDS)"#));
        assert_eq!(script.matches("\"--seed\"").count(), 1);
    }

    #[test]
    fn learners_parse_by_key_and_name_what_is_wrong() {
        assert_eq!(
            parse_learners("pi2, ilc,pi2").unwrap().0,
            [Learner::Pi2, Learner::Ilc]
        );
        assert!(parse_learners("ilc,ddpg").unwrap_err().contains("`ddpg`"));
        assert!(parse_learners(",").is_err());
        assert!(parse_learners("").unwrap_err().contains("no learner"));
        for bad in ["ilc,", "ilc,,pi2", ",ilc", "ilc, ,pi2"] {
            assert!(parse_learners(bad).unwrap_err().contains("empty"), "{bad}");
        }
    }
}
