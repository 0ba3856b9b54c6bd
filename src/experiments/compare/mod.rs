//! Without reward: the paper's ILC beside two learners from a reward (PI², PI^BB) and the
//! model-based contrast, on the same arm and task, counted in rollouts executed (see
//! [`crate::sim::paper::compare`]).
//!
//! JSON (`bernstein compare --json`): `{"learners": [{"key", "label", "settings", "seeds",
//! "rollouts_to_1mm", "rollouts_to_0_1mm" (null: not within budget), "final_rms" [m],
//! "floor" [m] (reward learners), "failed", "curve": [{"rollouts", "rms_median", "rms_q25",
//! "rms_q75"} [m]]}], "budget", "floor" [m], "plant", "noise", "disturbance", "seconds"}`;
//! a run stopped before every learner finished (Ctrl-C) has `"partial": true` and the
//! curves so far.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::sync::Arc;

use clap::{Args, ValueEnum};
use serde_json::json;

use super::{JobMode, OutputFile, OutputPath, Report, Steps};
use crate::sim::mechanics::arm::Arm;
use crate::sim::paper::compare::{
    self, CompareResult, CompareRun, CompareSettings, CurvePoint, Learner, LearnerResult,
};
use crate::sim::paper::reward::{Schedule, SearchSettings};
use crate::sim::{PAPER_DOF, Settings, SimError};

/// The comparison.
pub struct Compare;

/// What draws the comparison's figure (`--png`, `--svg`): the figures belong to a layer
/// above this one, which gives them at start ([`install_figures`]; the command line does).
pub struct FigureMaker {
    /// The figure as an SVG document.
    pub svg: fn(&CompareOutcome) -> String,
    /// An SVG document rasterised to PNG bytes.
    pub png: fn(&str) -> Result<Vec<u8>, String>,
}

static FIGURES: std::sync::OnceLock<FigureMaker> = std::sync::OnceLock::new();

/// Gives the comparison what draws its figure (the first call counts).
pub fn install_figures(maker: FigureMaker) {
    let _ = FIGURES.set(maker);
}

/// The comparison's result, with what draws it.
#[derive(Debug, Clone)]
pub struct CompareOutcome {
    pub result: CompareResult,
    /// The model's arm and q(0), for the canvas.
    pub arm: Arm<PAPER_DOF>,
    pub q0: [f64; PAPER_DOF],
    /// The learning settings it ran on.
    pub base: Settings,
    /// Wall-clock time of the run so far [s].
    pub seconds: f64,
    /// The part of it spent computing (in the browser the rest is the page's) [s].
    pub compute_seconds: f64,
    /// Not all learners have finished (a result streaming in, or cancelled).
    pub partial: bool,
}

impl CompareOutcome {
    /// Every learner's curve as CSV: one row per point (the model and the floor at 0
    /// rollouts, no spread) [m].
    pub fn csv(&self) -> String {
        let mut s = String::from("learner,rollouts,rms_median_m,rms_q25_m,rms_q75_m\n");
        for l in &self.result.learners {
            if l.curve.is_empty() {
                let v = l.final_rms;
                let _ = writeln!(s, "{},0,{v},{v},{v}", l.learner.key());
            }
            for p in &l.curve {
                let _ = writeln!(
                    s,
                    "{},{},{},{},{}",
                    l.learner.key(),
                    p.rollouts,
                    p.rms_median,
                    p.rms_q25,
                    p.rms_q75
                );
            }
        }
        if let Some((f, _)) = &self.result.floor {
            let _ = writeln!(s, "floor,0,{f},{f},{f}");
        }
        s
    }
}

/// The median error after at most `rollouts` rollouts (the model's whatever the count).
pub fn error_after(l: &LearnerResult, rollouts: usize) -> Option<f64> {
    if l.learner == Learner::Model {
        return Some(l.final_rms);
    }
    l.curve
        .iter()
        .rev()
        .find(|p: &&CurvePoint| p.rollouts <= rollouts)
        .map(|p| p.rms_median)
}

/// The run a slice at a time; partial results stream in (about fifty per run).
struct CompareSteps {
    run: Option<Result<CompareRun, SimError>>,
    base: Settings,
    params: CompareSettings,
    clock: crate::experiments::clock::Clock,
    /// Seconds spent in the slices.
    compute: f64,
    partial_at: std::cell::Cell<f64>,
}

/// The outcome of a run as far as it has come.
fn outcome_of(run: &CompareRun, seconds: f64, compute: f64) -> CompareOutcome {
    let setup = run.setup();
    CompareOutcome {
        result: run.result(),
        arm: setup.arm().clone(),
        q0: setup.q0.into(),
        base: setup.settings.clone(),
        seconds,
        compute_seconds: compute,
        partial: !run.is_done(),
    }
}

impl CompareSteps {
    /// A run of `params` on `base`, its clock started.
    fn new(base: &Settings, params: &CompareSettings) -> Self {
        CompareSteps {
            run: None,
            base: base.clone(),
            params: params.clone(),
            clock: crate::experiments::clock::Clock::start(),
            compute: 0.0,
            partial_at: std::cell::Cell::new(0.0),
        }
    }
}

impl Steps<CompareOutcome> for CompareSteps {
    fn step(&mut self) -> Option<Result<CompareOutcome, SimError>> {
        let Some(run) = &mut self.run else {
            // The first slice prepares the tracks (the ideal signal, the floor, the model).
            self.run = Some(CompareRun::new(&self.base, &self.params));
            return match &self.run {
                Some(Err(e)) => Some(Err(e.clone())),
                _ => None,
            };
        };
        let run = match run {
            Ok(r) => r,
            Err(e) => return Some(Err(e.clone())),
        };
        if run.is_done() {
            return Some(Ok(outcome_of(run, self.clock.seconds(), self.compute)));
        }
        let t0 = self.clock.seconds();
        run.step();
        self.compute += self.clock.seconds() - t0;
        None
    }

    fn progress(&self) -> f64 {
        match &self.run {
            Some(Ok(r)) => r.progress(),
            _ => 0.0,
        }
    }

    fn partial(&self) -> Option<CompareOutcome> {
        let Some(Ok(run)) = &self.run else {
            return None;
        };
        let p = run.progress();
        if p < self.partial_at.get() + 0.02 {
            return None;
        }
        self.partial_at.set(p);
        self.so_far()
    }

    fn so_far(&self) -> Option<CompareOutcome> {
        let Some(Ok(run)) = &self.run else {
            return None;
        };
        Some(outcome_of(run, self.clock.seconds(), self.compute))
    }
}

/// The exploration's schedule on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ScheduleKind {
    /// σ ← λ σ after every update (`--decay`).
    Decay,
    /// σ from the weighted spread of the elite perturbations, kept above `--decay` × σ0.
    Adapt,
}

/// Parses `ilc,pi2,pibb,model` (any of them, in any order; an empty name is refused).
fn parse_learners(s: &str) -> Result<LearnerList, String> {
    let mut out = Vec::new();
    if s.trim().is_empty() {
        return Err("no learner given: expected some of ilc, pi2, pibb, model".into());
    }
    for k in s.split(',').map(str::trim) {
        if k.is_empty() {
            return Err(format!(
                "`{s}`: an empty learner name (a comma too many); expected some of ilc, pi2, \
                 pibb, model"
            ));
        }
        let l = Learner::parse(k)
            .ok_or_else(|| format!("`{k}` is not a learner: expected ilc, pi2, pibb or model"))?;
        if !out.contains(&l) {
            out.push(l);
        }
    }
    Ok(LearnerList(out))
}

/// A list of learners (a newtype: clap reads `Vec<T>` as repeated values).
#[derive(Debug, Clone, PartialEq)]
pub struct LearnerList(pub Vec<Learner>);

/// The default decay λ of the exploration (as [`SearchSettings::default`]'s).
fn default_decay() -> f64 {
    match SearchSettings::default().schedule {
        Schedule::Decay(l) => l,
        Schedule::Adapt { floor } => floor,
    }
}

/// Options of `bernstein compare`.
#[derive(Debug, Args, Clone)]
pub struct CompareCli {
    /// The learners, comma-separated: ilc (the paper's, no reward), pi2 (reward per
    /// time step), pibb (reward per rollout), model (computed torque, no trials).
    #[arg(long, value_parser = parse_learners, default_value = "ilc,pi2,pibb,model")]
    pub learners: LearnerList,
    /// Rollouts each learner may execute on the arm, per seed (≤ 10 000).
    #[arg(long, default_value_t = compare::DEFAULT_BUDGET)]
    pub budget: usize,
    /// Seeds: the median and quartiles are over them (1 ..= 64).
    #[arg(long, default_value_t = compare::DEFAULT_SEEDS)]
    pub seeds: usize,
    /// The first seed of the reward learners' exploration.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// B, normalised Gaussian basis functions per task axis (5 ..= 100).
    #[arg(long, default_value_t = compare::DEFAULT_BASIS)]
    pub basis: usize,
    /// K, rollouts per update of the reward learners (2 ..= 1000).
    #[arg(long, default_value_t = SearchSettings::default().rollouts_per_update)]
    pub rollouts_per_update: usize,
    /// σ0, the initial exploration of every basis weight [N].
    #[arg(long, default_value_t = SearchSettings::default().sigma0)]
    pub sigma0: f64,
    /// How the exploration changes from update to update.
    #[arg(long, value_enum, default_value = "decay")]
    pub schedule: ScheduleKind,
    /// λ: σ ← λ σ per update (decay), or the floor of the adapted σ in units of σ0.
    #[arg(long, default_value_t = default_decay())]
    pub decay: f64,
    /// h, the eliteness of the path-integral weights exp(−h · normalised cost).
    #[arg(long, default_value_t = SearchSettings::default().eliteness)]
    pub eliteness: f64,
    /// The curves as CSV: learner, rollouts, median and quartiles [m].
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// The figure (error against rollouts, log–log) as PNG.
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
    /// The figure as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
}

impl CompareCli {
    /// The comparison's settings of these options.
    pub fn settings(&self) -> CompareSettings {
        let schedule = match self.schedule {
            ScheduleKind::Decay => Schedule::Decay(self.decay),
            ScheduleKind::Adapt => Schedule::Adapt { floor: self.decay },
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
            },
        }
    }
}

/// A learner's settings for the JSON.
fn learner_settings(p: &CompareSettings, l: Learner, base: &Settings) -> serde_json::Value {
    let s = &p.search;
    let schedule = match s.schedule {
        Schedule::Decay(l) => json!({"kind": "decay", "lambda": l}),
        Schedule::Adapt { floor } => json!({"kind": "adapt", "floor": floor}),
    };
    match l {
        Learner::Ilc => json!({
            "learning_gain_phi": base.gains.learning_gain,
            "forgetting": base.learning.forgetting,
            "q_filter_hz": base.learning.q_filter_hz,
        }),
        Learner::Pi2 | Learner::Pibb => json!({
            "basis": p.basis,
            "rollouts_per_update": s.rollouts_per_update,
            "eliteness": s.eliteness,
            "sigma0": s.sigma0,
            "schedule": schedule,
            "seed": s.seed,
        }),
        Learner::Model => json!({
            "bandwidth": crate::sim::paper::contrast::DEFAULT_BANDWIDTH,
        }),
    }
}

/// Millimetres with a sensible number of digits, or "—".
fn mm(v: Option<f64>) -> String {
    match v {
        Some(v) if v.is_finite() => {
            let mm = v * 1e3;
            if mm >= 0.1 {
                format!("{mm:.3} mm")
            } else {
                format!("{mm:.2e} mm")
            }
        }
        _ => "—".into(),
    }
}

/// A count of rollouts, or "> budget" when not within it.
pub fn count(v: Option<usize>, budget: usize) -> String {
    v.map_or_else(|| format!("> {budget}"), |n| n.to_string())
}

/// The summary table of an outcome, one row per learner.
pub fn table(o: &CompareOutcome) -> String {
    let r = &o.result;
    let budget = r.settings.budget;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:28} {:>8} {:>9} {:>12} {:>12} {:>12} {:>12}",
        "learner", "to 1 mm", "to 0.1 mm", "after 10", "after 100", "after 1000", "final"
    );
    for l in &r.learners {
        let _ = writeln!(
            out,
            "{:28} {:>8} {:>9} {:>12} {:>12} {:>12} {:>12}{}",
            l.learner.label(),
            count(l.rollouts_to[0], budget),
            count(l.rollouts_to[1], budget),
            mm(error_after(l, 10)),
            mm(error_after(l, 100)),
            mm(error_after(l, 1000)),
            mm(Some(l.final_rms)),
            l.failed
                .as_ref()
                .map(|f| format!("  (stopped: {f})"))
                .unwrap_or_default()
        );
    }
    if let Some((f, _)) = &r.floor {
        let _ = writeln!(
            out,
            "floor of the basis (B = {}, v_d fitted): {}",
            r.settings.basis,
            mm(Some(*f))
        );
    }
    out
}

impl JobMode for Compare {
    type Params = CompareSettings;
    type Outcome = CompareOutcome;
    type Cli = CompareCli;

    const KEY: &'static str = "compare";
    const LABEL: &'static str = "Without reward";
    const BLURB: &'static str = "ILC (eq. 41, no reward) beside PI² and PI^BB (learning from a \
         reward) and computed torque (eqs. 9–10): the error against rollouts executed.";
    const ABOUT: &'static str =
        "ILC beside reward-based learners (PI², PI^BB) and the model-based contrast.";
    const RUNS_THE_WORLD: bool = true;
    /// Every learner starts from ILC's first feedforward, gravity's included.
    const LEAVES_GRAVITY_OUT: bool = false;

    fn failure(&self, o: &CompareOutcome) -> Option<String> {
        o.result.learners.iter().find_map(|l| {
            l.failed
                .as_ref()
                .map(|f| format!("{}: {f}", l.learner.key()))
        })
    }

    fn default_params(&self, _base: &Settings) -> CompareSettings {
        CompareSettings::default()
    }

    fn cli_params(&self, _base: &Settings, cli: &CompareCli) -> CompareSettings {
        cli.settings()
    }

    fn start(
        &'static self,
        base: Settings,
        params: CompareSettings,
    ) -> Box<dyn Steps<CompareOutcome>> {
        Box::new(CompareSteps::new(&base, &params))
    }

    fn compute(&self, base: &Settings, p: &CompareSettings) -> Result<CompareOutcome, SimError> {
        let mut steps = CompareSteps::new(base, p);
        loop {
            if let Some(r) = steps.step() {
                return r;
            }
        }
    }

    fn report(&self, p: &CompareSettings, o: &CompareOutcome) -> Report {
        let r = &o.result;
        let base = &o.base;
        let learners: Vec<serde_json::Value> = r
            .learners
            .iter()
            .map(|l| {
                json!({
                    "key": l.learner.key(),
                    "label": l.learner.label(),
                    "settings": learner_settings(p, l.learner, base),
                    "seeds": l.seeds,
                    "rollouts_to_1mm": l.rollouts_to[0],
                    "rollouts_to_0_1mm": l.rollouts_to[1],
                    "final_rms": l.final_rms,
                    "floor": l.floor,
                    "failed": l.failed,
                    "curve": l.curve,
                })
            })
            .collect();
        let s = base;
        let mut json = json!({
            "learners": learners,
            "budget": p.budget,
            "floor": r.floor.as_ref().map(|f| f.0),
            "plant": {
                "error": s.plant.error.to_string(),
                "seed": s.plant.seed,
                "exact": s.plant.is_exact(),
            },
            "noise": s.noise,
            "disturbance": s.disturbance,
            "seconds": o.seconds,
            "compute_seconds": o.compute_seconds,
        });
        if o.partial {
            // Stopped before every learner finished (Ctrl-C): the curves so far.
            json["partial"] = json!(true);
        }
        let mut summary = format!(
            "compare: budget {} rollouts, {} seeds, B = {}, K = {}, σ0 = {} N; {:.2} s\n",
            p.budget, p.seeds, p.basis, p.search.rollouts_per_update, p.search.sigma0, o.seconds
        );
        summary.push_str(&table(o));
        let mut notes = Vec::new();
        if r.learners
            .iter()
            .any(|l| l.learner == Learner::Ilc && l.seeds == 1)
            && p.seeds > 1
            && !compare::world_is_random(base)
        {
            notes.push(
                "ILC has nothing random in a world without noise or random force: it runs once"
                    .into(),
            );
        }
        Report {
            notes,
            summary,
            json,
        }
    }

    fn cli_files(
        &self,
        cli: &CompareCli,
        _params: &CompareSettings,
        o: &Arc<CompareOutcome>,
    ) -> Result<Vec<OutputFile>, String> {
        let mut files = Vec::new();
        if let Some(path) = &cli.csv {
            files.push(OutputFile::bytes(
                OutputPath::File(path.clone()),
                o.csv().into_bytes(),
            ));
        }
        if cli.png.is_some() || cli.svg.is_some() {
            let f = FIGURES
                .get()
                .ok_or("--png and --svg: this build draws no figures (feature `app`)")?;
            let svg = (f.svg)(o);
            if let Some(path) = &cli.png {
                let bytes = (f.png)(&svg).map_err(|e| format!("cannot draw the figure: {e}"))?;
                files.push(OutputFile::bytes(OutputPath::File(path.clone()), bytes));
            }
            if let Some(path) = &cli.svg {
                files.push(OutputFile::bytes(
                    OutputPath::File(path.clone()),
                    svg.into_bytes(),
                ));
            }
        }
        Ok(files)
    }
}

/// The settings in a link (`&p=…`): learners joined by `+`, then budget, seeds, B, K,
/// σ0, the schedule (`decay:λ` or `adapt:floor`), h and the first seed, comma-separated.
pub fn link(p: &CompareSettings) -> String {
    let learners: Vec<&str> = p.learners.iter().map(|l| l.key()).collect();
    let s = &p.search;
    let schedule = match s.schedule {
        Schedule::Decay(l) => format!("decay:{l}"),
        Schedule::Adapt { floor } => format!("adapt:{floor}"),
    };
    format!(
        "{},{},{},{},{},{},{schedule},{},{}",
        learners.join("+"),
        p.budget,
        p.seeds,
        p.basis,
        s.rollouts_per_update,
        s.sigma0,
        s.eliteness,
        s.seed
    )
}

/// The settings of a link written by [`link`]; `None` when it does not parse or is out
/// of range.
pub fn from_link(text: &str) -> Option<CompareSettings> {
    let parts: Vec<&str> = text.split(',').collect();
    let [learners, budget, seeds, basis, k, sigma0, schedule, h, seed] = parts.as_slice() else {
        return None;
    };
    let schedule = match schedule.split_once(':')? {
        ("decay", l) => Schedule::Decay(l.parse().ok()?),
        ("adapt", f) => Schedule::Adapt {
            floor: f.parse().ok()?,
        },
        _ => return None,
    };
    let p = CompareSettings {
        learners: parse_learners(&learners.replace('+', ",")).ok()?.0,
        budget: budget.parse().ok()?,
        seeds: seeds.parse().ok()?,
        basis: basis.parse().ok()?,
        search: SearchSettings {
            rollouts_per_update: k.parse().ok()?,
            sigma0: sigma0.parse().ok()?,
            schedule,
            eliteness: h.parse().ok()?,
            seed: seed.parse().ok()?,
        },
    };
    p.validate().is_ok().then_some(p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_link_round_trips_and_refuses_what_is_out_of_range() {
        let mut p = CompareSettings::default();
        assert_eq!(from_link(&link(&p)), Some(p.clone()));
        p.learners = vec![Learner::Pibb, Learner::Ilc];
        p.search.schedule = Schedule::Adapt { floor: 0.1 };
        p.search.sigma0 = 0.25;
        assert_eq!(from_link(&link(&p)), Some(p.clone()));
        assert!(!link(&p).contains(['&', '=', '#', '%', ' ']));
        assert_eq!(from_link("ilc,0,5,20,10,0.5,decay:0.95,10,1"), None);
        assert_eq!(from_link("nope,100,5,20,10,0.5,decay:0.95,10,1"), None);
        assert_eq!(from_link("ilc,100"), None);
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
