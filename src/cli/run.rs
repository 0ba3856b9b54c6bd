//! `bernstein run`: learning trials headless.

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use clap::Args;
use serde_json::json;

use bernstein::sim::gravity::{self, GravityReport};
use bernstein::sim::ilc::check_trial_count;
use bernstein::sim::{IdealSolution, PAPER_DOF, Session4, TrialMetrics, TrialRecord};

use super::SettingsArgs;
use super::curve_args::CurveArgs;

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub settings: SettingsArgs,
    #[command(flatten)]
    pub curve: Box<CurveArgs>,
    /// Number of learning trials (1 ..= 10 000).
    #[arg(long, default_value_t = 10)]
    pub trials: usize,
    /// Write the results as JSON to a file, or `-` for standard output.
    #[arg(long)]
    pub json: Option<String>,
    /// Write the time series of every trial and of the ideal solution as CSV files into DIR.
    #[arg(long, value_name = "DIR")]
    pub csv: Option<PathBuf>,
}

fn opt(v: Option<f64>, scale: f64) -> String {
    v.map_or("-".into(), |v| format!("{:.6}", v * scale))
}

pub fn table(metrics: &[TrialMetrics]) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "{:>5}  {:>13}  {:>13}  {:>15}  {:>16}",
        "trial", "rms|dx| [mm]", "max|dx| [mm]", "rms|v-v_d| [N]", "rms|q-q_d| [rad]"
    );
    for m in metrics {
        let _ = writeln!(
            s,
            "{:>5}  {:>13.6}  {:>13.6}  {:>15}  {:>16}",
            m.trial,
            m.rms_pos_err * 1e3,
            m.max_pos_err * 1e3,
            opt(m.rms_v_err, 1.0),
            opt(m.rms_q_err, 1.0)
        );
    }
    s
}

/// What gravity does to the ideal motion (Section 6), one line per number.
fn gravity_lines(g: &GravityReport) -> String {
    let v0 = g.initial_feedforward;
    format!(
        "gravity {:.5} m/s², compensation {}; trial 1 starts from v_0 = ({:.4}, {:.4}) N\n\
         along q_d: rms|g| {:.4} N·m, rms|g2| {:.4} N·m (no v can produce g2), \
         rms|(J+)^T g| left to v {:.4} N\n\
         against the horizontal plane: rms|q_d - q_d(5)| {:.3e} rad, \
         rms|(v_d - v_d(5)) - (J+)^T g| {:.3e} N\n",
        g.acceleration,
        g.compensation.name(),
        v0[0],
        v0[1],
        g.rms_g,
        g.rms_g2,
        g.rms_task_force,
        g.rms_q_shift,
        g.rms_v_shift_residual
    )
}

pub fn run(a: &RunArgs) -> Result<()> {
    let settings = a.curve.apply(a.settings.load()?)?;
    check_trial_count(a.trials)?;
    let mut session = Session4::new(&settings)?;
    if let Some(dir) = &a.csv {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut failure = None;
    for _ in 0..a.trials {
        match session.step() {
            Ok(rec) => {
                if let Some(dir) = &a.csv {
                    write_trial_csv(dir, &session, &rec)?;
                }
            }
            Err(e) => {
                failure = Some(e);
                break;
            }
        }
    }
    let exp = session.experiment();
    let to_stdout = a.json.as_deref() == Some("-");
    let out = table(session.metrics());
    if to_stdout {
        eprint!("{out}");
    } else {
        print!("{out}");
    }
    let ideal = session.ideal().ok();
    if let Err(e) = session.ideal() {
        eprintln!("note: no ideal signal: {e}");
    }
    if let (Some(dir), Some(id)) = (&a.csv, ideal) {
        write_ideal_csv(dir, &session, id)?;
    }
    let gravity = match ideal {
        Some(id) => gravity::report(exp, id)?,
        None => None,
    };
    if let Some(g) = &gravity {
        let text = gravity_lines(g);
        if to_stdout {
            eprint!("{text}");
        } else {
            print!("{text}");
        }
    }
    if let Some(dest) = &a.json {
        let doc = json!({
            "params": &exp.settings,
            "dt": exp.dt,
            "duration": exp.duration(),
            "steps": exp.steps,
            "ideal": ideal.map(|i| json!({ "v_max": i.v_max })),
            "ideal_error": session.ideal().err().map(|e| e.to_string()),
            "trials": session.metrics(),
            "gravity": gravity,
            "error": failure.as_ref().map(|e| e.to_string()),
        });
        let text = serde_json::to_string_pretty(&doc)?;
        if to_stdout {
            println!("{text}");
        } else {
            std::fs::write(dest, text + "\n").with_context(|| format!("cannot write {dest}"))?;
        }
    }
    match failure {
        Some(e) => Err(e).context(format!(
            "trial {} failed ({} trials finished)",
            session.trial_count() + 1,
            session.trial_count()
        )),
        None => Ok(()),
    }
}

fn header(cols: &mut String, prefix: &str, n: usize) {
    for i in 1..=n {
        let _ = write!(cols, ",{prefix}{i}");
    }
}

fn write_file(path: &Path, text: &str) -> Result<()> {
    let mut f =
        std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    f.write_all(text.as_bytes())?;
    Ok(())
}

fn write_trial_csv(dir: &Path, s: &Session4, rec: &TrialRecord<PAPER_DOF>) -> Result<()> {
    let exp = s.experiment();
    let mut out = String::from("t");
    header(&mut out, "q", PAPER_DOF);
    header(&mut out, "qdot", PAPER_DOF);
    out.push_str(",x,y,xdot,ydot,xd,yd,xd_dot,yd_dot,vx,vy,vx_next,vy_next\n");
    for i in 0..rec.t.len() {
        let tg = exp.target_at(i);
        let _ = write!(out, "{}", rec.t[i]);
        for v in rec.q[i].iter().chain(&rec.q_dot[i]) {
            let _ = write!(out, ",{v}");
        }
        let (x, xd, v, vn) = (rec.x[i], rec.x_dot[i], rec.v[i], rec.v_next[i]);
        let _ = writeln!(
            out,
            ",{},{},{},{},{},{},{},{},{},{},{},{}",
            x[0], x[1], xd[0], xd[1], tg.x.x, tg.x.y, tg.xd.x, tg.xd.y, v[0], v[1], vn[0], vn[1]
        );
    }
    write_file(&dir.join(format!("trial-{:03}.csv", rec.trial)), &out)
}

fn write_ideal_csv(dir: &Path, s: &Session4, id: &IdealSolution<PAPER_DOF>) -> Result<()> {
    let exp = s.experiment();
    let mut out = String::from("t");
    header(&mut out, "q", PAPER_DOF);
    header(&mut out, "qdot", PAPER_DOF);
    out.push_str(",x,y,xd,yd,vdx,vdy\n");
    for i in 0..id.t.len() {
        let tg = exp.target_at(i);
        let _ = write!(out, "{}", id.t[i]);
        for v in id.q[i].iter().chain(&id.q_dot[i]) {
            let _ = write!(out, ",{v}");
        }
        let _ = writeln!(
            out,
            ",{},{},{},{},{},{}",
            id.x[i][0], id.x[i][1], tg.x.x, tg.x.y, id.v[i][0], id.v[i][1]
        );
    }
    write_file(&dir.join("ideal.csv"), &out)
}
