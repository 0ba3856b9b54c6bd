//! The CSV files of `bernstein handwriting --csv DIR` (the conventions of `run --csv`:
//! one row per sample t_i = i dt, SI units, a header naming every column).

use std::fmt::Write as _;

use crate::sim::paper::handwriting::{HandwritingRun, HandwritingTrial};

fn header(out: &mut String, names: &[&str]) {
    out.push_str(&names.join(","));
    out.push('\n');
}

fn row(out: &mut String, values: impl IntoIterator<Item = f64>) {
    let mut first = true;
    for v in values {
        if !first {
            out.push(',');
        }
        first = false;
        let _ = write!(out, "{v}");
    }
    out.push('\n');
}

/// `ideal.csv`: the target, the ideal motion and signals.
pub fn ideal(run: &HandwritingRun) -> String {
    let (task, id) = (&run.task, &run.ideal);
    let mut out = String::new();
    header(
        &mut out,
        &[
            "t", "xd", "yd", "zd", "xd_dot", "yd_dot", "zd_dot", "f_d", "q_d1", "q_d2", "q_d3",
            "q_d4", "v_dx", "v_dy", "v_dz", "sigma_d", "nx", "ny", "nz",
        ],
    );
    for (i, t) in task.times().into_iter().enumerate() {
        let tg = &task.target[2 * i];
        let q = id.q[i];
        let (v, n) = (id.v[i], id.normal[i]);
        row(
            &mut out,
            [t, tg.x.x, tg.x.y, tg.x.z, tg.xd.x, tg.xd.y, tg.xd.z]
                .into_iter()
                .chain([task.pressing_force[i]])
                .chain(q)
                .chain(v)
                .chain([id.sigma[i]])
                .chain(n),
        );
    }
    out
}

/// `trial-<k>.csv`: one trial's motion, force and the signals it applied and learned.
pub fn trial(run: &HandwritingRun, tr: &HandwritingTrial) -> String {
    let task = &run.task;
    let mut out = String::new();
    header(
        &mut out,
        &[
            "t",
            "q1",
            "q2",
            "q3",
            "q4",
            "x",
            "y",
            "z",
            "xdot",
            "ydot",
            "zdot",
            "f",
            "f_d",
            "phi",
            "vx",
            "vy",
            "vz",
            "sigma",
            "vx_next",
            "vy_next",
            "vz_next",
            "sigma_next",
        ],
    );
    for (i, t) in task.times().into_iter().enumerate().take(tr.x.len()) {
        row(
            &mut out,
            [t].into_iter()
                .chain(tr.q[i])
                .chain(tr.x[i])
                .chain(tr.x_dot[i])
                .chain([tr.force[i], task.pressing_force[i], tr.phi[i]])
                .chain(tr.v[i])
                .chain([tr.sigma[i]])
                .chain(tr.v_next[i])
                .chain([tr.sigma_next[i]]),
        );
    }
    out
}

/// One row per trial: the numbers of `bernstein handwriting --json`'s `trials` (SI units).
pub fn metrics(run: &HandwritingRun) -> String {
    let mut out = String::new();
    header(
        &mut out,
        &[
            "trial",
            "rms_tangential_err",
            "max_tangential_err",
            "rms_force_err",
            "max_force_err",
            "min_force",
            "lift_fraction",
            "max_phi",
            "rms_v_err",
            "rms_sigma_err",
            "rms_q_err",
        ],
    );
    for m in run.metrics() {
        row(
            &mut out,
            [
                m.trial as f64,
                m.rms_tangential_err,
                m.max_tangential_err,
                m.rms_force_err,
                m.max_force_err,
                m.min_force,
                m.lift_fraction,
                m.max_phi,
                m.rms_v_err,
                m.rms_sigma_err,
                m.rms_q_err,
            ],
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::task::handwriting_presets as hw;

    #[test]
    fn one_row_per_sample_with_every_column_and_the_numbers_of_the_run() {
        let mut run = HandwritingRun::new(&hw::default_settings()).unwrap();
        run.run(2).unwrap();
        let n = run.task.steps + 1;
        for (text, columns) in [(ideal(&run), 19), (trial(&run, &run.trials[1]), 22)] {
            let lines: Vec<&str> = text.lines().collect();
            assert_eq!(lines.len(), n + 1);
            assert!(lines.iter().all(|l| l.split(',').count() == columns));
        }
        // The force column of the trial file is the trial's f_k, read back exactly.
        let text = trial(&run, &run.trials[1]);
        let f: Vec<f64> = text
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(11).unwrap().parse().unwrap())
            .collect();
        assert_eq!(f, run.trials[1].force);
        // The table: a header and one row per trial, the trial numbers in order.
        let table = metrics(&run);
        let rows: Vec<&str> = table.lines().skip(1).collect();
        assert_eq!(rows.len(), 2);
        assert!(rows[1].starts_with("2,"));
        let rms: f64 = rows[1].split(',').nth(1).unwrap().parse().unwrap();
        assert_eq!(rms, run.metrics()[1].rms_tangential_err);
    }
}
