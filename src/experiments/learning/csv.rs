//! The learning session's tables as CSV: the per-trial metrics (one row per trial, SI
//! units) and the time series of a trial or of the ideal solution (the files of
//! `bernstein run --csv`). The app's Export menu and the command line write the same.

use std::io::{self, Write};

use crate::sim::{IdealSolution, PAPER_DOF, Setup, TrialMetrics, TrialRecord};

/// The header of [`metrics_csv`].
pub const METRICS_HEADER: &str = "trial,rms_pos_err_m,max_pos_err_m,rms_pos_err_inked_m,\
rms_vel_err_m_per_s,rms_v_err_n,rms_v_applied_err_n,rms_q_err_rad";

/// The ideal solution's file of `bernstein run --csv`.
pub const IDEAL_FILE: &str = "ideal.csv";

/// Trial k's file of `bernstein run --csv`.
pub fn trial_file(trial: usize) -> String {
    format!("trial-{trial:03}.csv")
}

/// The trial of a [`trial_file`] name (`trial-<digits>.csv`).
pub fn trial_of_file(name: &str) -> Option<usize> {
    let k = name.strip_prefix("trial-")?.strip_suffix(".csv")?;
    if k.is_empty() || !k.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    k.parse().ok()
}

/// Whether `name` is a file `run --csv` writes: a [`trial_file`] or [`IDEAL_FILE`].
pub fn is_run_file(name: &str) -> bool {
    name == IDEAL_FILE || trial_of_file(name).is_some()
}

fn opt(v: Option<f64>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// The column [`metrics_csv`] adds with noise on the measured position.
pub const MEASURED_COLUMN: &str = "rms_pos_err_measured_m";

/// One row per trial: its number and errors (an empty field where there is none, e.g.
/// without an ideal signal). With noise on the measured position, a last column
/// [`MEASURED_COLUMN`] gives the error the sensor saw beside the true one.
pub fn metrics_csv(metrics: &[TrialMetrics]) -> String {
    let measured = metrics.iter().any(|m| m.rms_pos_err_measured.is_some());
    let mut s = String::from(METRICS_HEADER);
    if measured {
        s.push(',');
        s.push_str(MEASURED_COLUMN);
    }
    s.push('\n');
    for m in metrics {
        s.push_str(&format!(
            "{},{},{},{},{},{},{},{}",
            m.trial,
            m.rms_pos_err,
            m.max_pos_err,
            opt(m.rms_pos_err_inked),
            m.rms_vel_err,
            opt(m.rms_v_err),
            opt(m.rms_v_applied_err),
            opt(m.rms_q_err)
        ));
        if measured {
            s.push(',');
            s.push_str(&opt(m.rms_pos_err_measured));
        }
        s.push('\n');
    }
    s
}

fn header(w: &mut dyn Write, prefix: &str, n: usize) -> io::Result<()> {
    for i in 1..=n {
        write!(w, ",{prefix}{i}")?;
    }
    Ok(())
}

/// A trial's time series (`trial-NNN.csv` of `run --csv`): t, q, q̇, x, ẋ, x_d, ẋ_d, the
/// signal applied and the one learnt.
pub fn write_trial_csv(
    w: &mut dyn Write,
    exp: &Setup<PAPER_DOF>,
    rec: &TrialRecord<PAPER_DOF>,
) -> io::Result<()> {
    w.write_all(b"t")?;
    header(w, "q", PAPER_DOF)?;
    header(w, "qdot", PAPER_DOF)?;
    w.write_all(b",x,y,xdot,ydot,xd,yd,xd_dot,yd_dot,vx,vy,vx_next,vy_next\n")?;
    for i in 0..rec.t.len() {
        let tg = exp.target_at(i);
        write!(w, "{}", rec.t[i])?;
        for v in rec.q[i].iter().chain(&rec.q_dot[i]) {
            write!(w, ",{v}")?;
        }
        let (x, xd, v, vn) = (rec.x[i], rec.x_dot[i], rec.v[i], rec.v_next[i]);
        writeln!(
            w,
            ",{},{},{},{},{},{},{},{},{},{},{},{}",
            x[0], x[1], xd[0], xd[1], tg.x.x, tg.x.y, tg.xd.x, tg.xd.y, v[0], v[1], vn[0], vn[1]
        )?;
    }
    Ok(())
}

/// The ideal solution's time series (`ideal.csv` of `run --csv`).
pub fn write_ideal_csv(
    w: &mut dyn Write,
    exp: &Setup<PAPER_DOF>,
    id: &IdealSolution<PAPER_DOF>,
) -> io::Result<()> {
    w.write_all(b"t")?;
    header(w, "q", PAPER_DOF)?;
    header(w, "qdot", PAPER_DOF)?;
    w.write_all(b",x,y,xd,yd,vdx,vdy\n")?;
    for i in 0..id.t.len() {
        let tg = exp.target_at(i);
        write!(w, "{}", id.t[i])?;
        for v in id.q[i].iter().chain(&id.q_dot[i]) {
            write!(w, ",{v}")?;
        }
        writeln!(
            w,
            ",{},{},{},{},{},{}",
            id.x[i][0], id.x[i][1], tg.x.x, tg.x.y, id.v[i][0], id.v[i][1]
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::{Session4, task::presets};

    #[test]
    fn one_metrics_row_per_trial_and_one_time_series_row_per_sample() {
        let mut s = Session4::new(&presets::paper()).unwrap();
        s.run(3).unwrap();
        let text = metrics_csv(s.metrics());
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], METRICS_HEADER);
        assert_eq!(lines.len(), 4);
        let cols = METRICS_HEADER.split(',').count();
        for (k, l) in lines[1..].iter().enumerate() {
            let f: Vec<&str> = l.split(',').collect();
            assert_eq!(f.len(), cols);
            assert_eq!(f[0], (k + 1).to_string());
            assert!(f[1].parse::<f64>().unwrap() > 0.0);
        }
        let rec = s.records().last().unwrap();
        let mut out = Vec::new();
        write_trial_csv(&mut out, s.setup(), rec).unwrap();
        let text = String::from_utf8(out).unwrap();
        assert_eq!(text.lines().count(), rec.t.len() + 1);
    }
}
