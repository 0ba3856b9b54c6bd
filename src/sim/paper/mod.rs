//! The paper's experiments as pure maths: settings in, plain results out. Each builds on
//! the mechanics, the tools and the task; one experiment imports another only for what it
//! compares with (the ideal signal, learning sessions).
//!
//! | file | what |
//! |---|---|
//! | [`ideal`] | v_d(t), q_d(t) of Section 4 (eqs. (28)–(30)) |
//! | [`ilc`] | the learning update (eq. (41)) and the record of one trial |
//! | [`world`] | one trial's world outside the paper's: sensor noise, forces from outside, the true arm's kernel |
//! | [`session`] | a learning session: trials one after another, their history |
//! | [`gravity_report`] | Section 6: what gravity (eqs. (46)–(47), (53), (55)) does to the ideal motion |
//! | [`handwriting`] | handwriting on a surface with pressing-force learning, Sections 7–8 (eqs. (58)–(77)) |
//! | [`reach`] | reaching by the virtual spring-damper, eqs. (13)–(15) |
//! | [`geodesic`] | geodesics of the inertia metric to N_P', eqs. (6), (18)–(19) |
//! | [`variability`] | perturbed initial postures, Section 8 |
//! | [`reward`] | learning from a reward beside ILC: a feedforward basis, PI^BB and PI², the basis's floor |
//! | [`chain`] | the controller, learning and the ideal signal on any arm from a robot description |
//! | [`compare`] | ILC beside CMA-ES, PI², PI^BB and the model-based contrast, counted in rollouts; the basis optimum |
//! | [`contrast`] | pseudo-inverse IK + computed torque, eqs. (9)–(10) |

pub mod chain;
pub mod compare;
pub mod contrast;
pub mod geodesic;
pub mod gravity_report;
pub mod handwriting;
pub mod ideal;
pub mod ilc;
pub mod reach;
pub mod reward;
pub mod session;
pub mod variability;
pub mod world;
