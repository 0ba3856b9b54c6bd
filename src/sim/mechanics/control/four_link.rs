//! The kernel of [`Plant`] for the paper's four links, two links per SSE2 register.

use nalgebra::Vector2;

use super::super::lanes::{F2, lane};
use super::super::linalg::{Block4, Diag4};
use super::super::trig::{
    CarriedTrig, HALF_ANGLE, LinkTrig, TINY_ANGLE, half_sin_cos_lanes, tiny_sin_cos_lanes,
};
use super::checks::state_ok;
use super::kernel::Kernel;
use super::{CurvePoint, Plant, TaskPd};

/// The kernel of [`Plant`] for four links in lane pairs, two links per SSE2 register:
/// the paper's arm. The same mathematics and results to rounding (the tests compare the
/// two); what differs is the grouping. The link trigonometry is held as lanes (0, 1),
/// (2, 3), so the six link pairs come out two at a time as
/// P1 = ((0, 2), (1, 3)), P2 = ((0, 3), (1, 2)), P3 = ((0, 1), (2, 3)).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Plant4 {
    /// a_jk for the pairs P1, P2, P3.
    a_p1: F2,
    a_p2: F2,
    a_p3: F2,
    /// (−a01, a01) and (−a23, a23).
    a_p3n01: F2,
    a_p3n23: F2,
    /// The constant diagonal a_jj of H.
    diag: Diag4,
    /// Link lengths (l0, l1), (l2, l3) and their negatives.
    l01: F2,
    l23: F2,
    nl01: F2,
    nl23: F2,
    /// Diagonal of C0 in lanes.
    c01: F2,
    c23: F2,
}

/// [`LinkTrig`] in lane pairs: sin θ and cos θ of links (0, 1) and (2, 3).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Trig4 {
    s01: F2,
    s23: F2,
    c01: F2,
    c23: F2,
}

/// Angle addition in lanes: (sin, cos) of θ + d from those of θ and of d.
#[inline(always)]
fn rotate_lanes(t: &Trig4, (sd01, cd01): (F2, F2), (sd23, cd23): (F2, F2)) -> Trig4 {
    Trig4 {
        s01: t.s01 * cd01 + t.c01 * sd01,
        s23: t.s23 * cd23 + t.c23 * sd23,
        c01: t.c01 * cd01 - t.s01 * sd01,
        c23: t.c23 * cd23 - t.s23 * sd23,
    }
}

/// [`LinkTrig::rotated`] beyond [`TINY_ANGLE`], out of line (see [`LinkTrig::rotated`]).
#[cold]
#[inline(never)]
fn rotated4_large<const N: usize>(t: &Trig4, d: &[f64; N]) -> Trig4 {
    let r = CarriedTrig::<N>::link_trig(t).rotated(d);
    <Trig4 as CarriedTrig<N>>::exact(&r)
}

/// [`Posture`] in lane pairs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Posture4 {
    /// H(θ), ready to solve.
    h: Block4,
    /// a_jk sin(θ_j − θ_k) for the pairs P1, P2, P3.
    b_p1: F2,
    b_p2: F2,
    /// For P3, (−b01, b01) and (−b23, b23).
    b01: F2,
    b23: F2,
    /// The columns of J_θ, lanes (0, 1) and (2, 3).
    jx01: F2,
    jx23: F2,
    jy01: F2,
    jy23: F2,
    x: F2,
    ok: bool,
}

/// [`ConstrainedPosture`] in lane pairs.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Constrained4 {
    p: Posture4,
    yx01: F2,
    yx23: F2,
    yy01: F2,
    yy23: F2,
    /// (J_θ H⁻¹ J_θᵀ)⁻¹, columns.
    mi0: F2,
    mi1: F2,
    ok: bool,
}

/// An array from two lane pairs (0 beyond N, which is 4 wherever a [`Plant4`] exists).
#[inline(always)]
fn from_lanes<const N: usize>(a: F2, b: F2) -> [f64; N] {
    let v = [a.lo(), a.hi(), b.lo(), b.hi()];
    std::array::from_fn(|i| v.get(i).copied().unwrap_or(0.0))
}

#[inline(always)]
fn vec2(v: Vector2<f64>) -> F2 {
    F2::new(v.x, v.y)
}

impl Plant4 {
    /// The lane-pair kernel of a four-link plant in the horizontal plane; `None` for any
    /// other number of links or with gravity.
    pub fn new<const N: usize>(p: &Plant<N>) -> Option<Self> {
        // Gravity (Section 6) runs on the generic kernel.
        if N != 4 || p.gravity.is_some() {
            return None;
        }
        let a = |j: usize, k: usize| lane(&p.arm.a[j], k);
        Some(Plant4 {
            a_p1: F2::new(a(0, 2), a(1, 3)),
            a_p2: F2::new(a(0, 3), a(1, 2)),
            a_p3: F2::new(a(0, 1), a(2, 3)),
            a_p3n01: F2::new(-a(0, 1), a(0, 1)),
            a_p3n23: F2::new(-a(2, 3), a(2, 3)),
            diag: Diag4::new(&std::array::from_fn(|j| a(j, j))),
            l01: F2::pair(&p.arm.lengths, 0),
            l23: F2::pair(&p.arm.lengths, 2),
            nl01: F2::splat(0.0) - F2::pair(&p.arm.lengths, 0),
            nl23: F2::splat(0.0) - F2::pair(&p.arm.lengths, 2),
            c01: F2::pair(&p.c0, 0),
            c23: F2::pair(&p.c0, 2),
        })
    }

    /// −h − L⁻ᵀ C0 q̇ in lanes, see [`Plant::passive_force`].
    #[inline(always)]
    fn passive_force(&self, p: &Posture4, w01: F2, w23: F2) -> (F2, F2) {
        // q̇ = L⁻¹ θ̇ and the damping torque −C0 q̇ seen in absolute angles.
        let qd01 = w01 - F2::new(0.0, w01.lo());
        let qd23 = w23 - F2::new(w01.hi(), w23.lo());
        let cq01 = self.c01 * qd01;
        let cq23 = self.c23 * qd23;
        let mut t01 = F2::new(cq01.hi(), cq23.lo()) - cq01;
        let mut t23 = F2::new(cq23.hi(), 0.0) - cq23;
        // h_j += b_jk θ̇_k², h_k −= b_jk θ̇_j², pair by pair.
        let s01 = w01 * w01;
        let s23 = w23 * w23;
        t01 -= p.b_p1 * s23;
        t23 += p.b_p1 * s01;
        let s23s = s23.swap();
        t01 -= p.b_p2 * s23s;
        t23 += (p.b_p2 * s01).swap();
        // P3 pairs neighbours in a lane pair: (−b01 θ̇1², b01 θ̇0²) and (−b23 θ̇3², b23 θ̇2²).
        t01 += p.b01 * s01.swap();
        t23 += p.b23 * s23s;
        (t01, t23)
    }

    /// ẋ = J_θ θ̇ as (ẋ, ẏ).
    #[inline(always)]
    fn endpoint_velocity(p: &Posture4, w01: F2, w23: F2) -> F2 {
        let ex = p.jx01 * w01 + p.jx23 * w23;
        let ey = p.jy01 * w01 + p.jy23 * w23;
        F2::unpack_lo(ex, ey) + F2::unpack_hi(ex, ey)
    }
}

impl<const N: usize> CarriedTrig<N> for Trig4 {
    #[inline(always)]
    fn exact(t: &LinkTrig<N>) -> Trig4 {
        Trig4 {
            s01: F2::pair(&t.sin, 0),
            s23: F2::pair(&t.sin, 2),
            c01: F2::pair(&t.cos, 0),
            c23: F2::pair(&t.cos, 2),
        }
    }

    #[inline(always)]
    fn link_trig(&self) -> LinkTrig<N> {
        let t = self;
        LinkTrig {
            sin: from_lanes(t.s01, t.s23),
            cos: from_lanes(t.c01, t.c23),
        }
    }

    #[inline(always)]
    fn rotated(&self, d: &[f64; N]) -> Trig4 {
        let t = self;
        let d01 = F2::pair(d, 0);
        let d23 = F2::pair(d, 2);
        if F2::abs_below(d01, d23, TINY_ANGLE) {
            // LinkTrig::rotated in lanes: the same polynomials, the same operations.
            rotate_lanes(t, tiny_sin_cos_lanes(d01), tiny_sin_cos_lanes(d23))
        } else {
            rotated4_large(t, d)
        }
    }

    #[inline(always)]
    fn rotated_half(&self, d: &[f64; N]) -> Trig4 {
        let t = self;
        let d01 = F2::pair(d, 0);
        let d23 = F2::pair(d, 2);
        if F2::abs_below(d01, d23, HALF_ANGLE) {
            // LinkTrig::rotated_half in lanes.
            rotate_lanes(t, half_sin_cos_lanes(d01), half_sin_cos_lanes(d23))
        } else {
            CarriedTrig::<N>::rotated(t, d)
        }
    }
}

impl<const N: usize> Kernel<N> for Plant4 {
    type Trig = Trig4;
    type Posture = Posture4;
    type Constrained = Constrained4;

    #[inline(always)]
    fn posture(&self, t: &Trig4) -> Posture4 {
        let Trig4 { s01, s23, c01, c23 } = *t;
        // cos(θ_j − θ_k) = c_j c_k + s_j s_k, sin(θ_j − θ_k) = s_j c_k − c_j s_k.
        let (c32, s32) = (c23.swap(), s23.swap());
        let (cj, ck) = (F2::unpack_lo(c01, c23), F2::unpack_hi(c01, c23));
        let (sj, sk) = (F2::unpack_lo(s01, s23), F2::unpack_hi(s01, s23));
        let cos_p1 = c01 * c23 + s01 * s23;
        let sin_p1 = s01 * c23 - c01 * s23;
        let cos_p2 = c01 * c32 + s01 * s32;
        let sin_p2 = s01 * c32 - c01 * s32;
        let cos_p3 = cj * ck + sj * sk;
        let sin_p3 = sj * ck - cj * sk;
        let (h, ok) = Block4::new(
            &self.diag,
            self.a_p1 * cos_p1,
            self.a_p2 * cos_p2,
            self.a_p3 * cos_p3,
        );
        let jx01 = self.nl01 * s01;
        let jx23 = self.nl23 * s23;
        let jy01 = self.l01 * c01;
        let jy23 = self.l23 * c23;
        // x = (Σ jy_i, −Σ jx_i).
        let (sx, sy) = (jy01 + jy23, jx01 + jx23);
        let x = (F2::unpack_lo(sx, sy) + F2::unpack_hi(sx, sy)) * F2::new(1.0, -1.0);
        Posture4 {
            h,
            b_p1: self.a_p1 * sin_p1,
            b_p2: self.a_p2 * sin_p2,
            b01: self.a_p3n01 * F2::splat(sin_p3.lo()),
            b23: self.a_p3n23 * F2::splat(sin_p3.hi()),
            jx01,
            jx23,
            jy01,
            jy23,
            x,
            ok,
        }
    }

    #[inline(always)]
    fn factored(p: &Posture4) -> bool {
        p.ok
    }

    #[inline(always)]
    fn endpoint(p: &Posture4) -> Vector2<f64> {
        Vector2::new(p.x.lo(), p.x.hi())
    }

    #[inline(always)]
    fn state_ok(p: &Posture4, q: &[f64; N], qd: &[f64; N]) -> bool {
        let jx = [p.jx01.lo(), p.jx01.hi(), p.jx23.lo(), p.jx23.hi()];
        let jy = [p.jy01.lo(), p.jy01.hi(), p.jy23.lo(), p.jy23.hi()];
        state_ok(q, qd, &jx, &jy)
    }

    #[inline(always)]
    fn tracking(
        &self,
        pd: &TaskPd,
        kd: f64,
        p: &Posture4,
        w: &[f64; N],
        target: &CurvePoint,
        v: Vector2<f64>,
    ) -> ([f64; N], Vector2<f64>) {
        let w01 = F2::pair(w, 0);
        let w23 = F2::pair(w, 2);
        let xd = Self::endpoint_velocity(p, w01, w23);
        let (mut t01, mut t23) = self.passive_force(p, w01, w23);
        let f = vec2(v)
            - (p.x - vec2(target.x)) * F2::splat(pd.stiffness)
            - (xd - vec2(target.xd)) * F2::splat(kd);
        let (fx, fy) = (F2::splat(f.lo()), F2::splat(f.hi()));
        t01 += p.jx01 * fx + p.jy01 * fy;
        t23 += p.jx23 * fx + p.jy23 * fy;
        let (a01, a23) = p.h.solve(t01, t23);
        (from_lanes(a01, a23), Vector2::new(xd.lo(), xd.hi()))
    }

    #[inline(always)]
    fn constrained_posture(&self, t: &Trig4) -> Constrained4 {
        let p = <Self as Kernel<N>>::posture(self, t);
        let (yx01, yx23) = p.h.solve(p.jx01, p.jx23);
        let (yy01, yy23) = p.h.solve(p.jy01, p.jy23);
        let m00 = (p.jx01 * yx01 + p.jx23 * yx23).sum();
        let m01 = (p.jx01 * yy01 + p.jx23 * yy23).sum();
        let m10 = (p.jy01 * yx01 + p.jy23 * yx23).sum();
        let m11 = (p.jy01 * yy01 + p.jy23 * yy23).sum();
        let det = m00 * m11 - m01 * m10;
        let r = 1.0 / det;
        // As in Plant::constrained_posture.
        let ok = p.ok & (det.abs() > 1e-300) & (r.abs() > 0.0);
        Constrained4 {
            p,
            yx01,
            yx23,
            yy01,
            yy23,
            mi0: F2::new(m11 * r, -m10 * r),
            mi1: F2::new(-m01 * r, m00 * r),
            ok,
        }
    }

    #[inline(always)]
    fn base(cp: &Constrained4) -> &Posture4 {
        &cp.p
    }

    #[inline(always)]
    fn solvable(cp: &Constrained4) -> bool {
        cp.ok
    }

    #[inline(always)]
    fn constrained(
        &self,
        cp: &Constrained4,
        w: &[f64; N],
        target: &CurvePoint,
    ) -> ([f64; N], Vector2<f64>) {
        let p = &cp.p;
        let w01 = F2::pair(w, 0);
        let w23 = F2::pair(w, 2);
        let (t01, t23) = self.passive_force(p, w01, w23);
        let (z01, z23) = p.h.solve(t01, t23);
        // ẍ_d − J̇θ̇ − J_θ H⁻¹ τ, as in Plant::constrained.
        let (s01, s23) = (w01 * w01, w23 * w23);
        let ax = (s01 * p.jy01 - p.jx01 * z01) + (s23 * p.jy23 - p.jx23 * z23);
        let ay = (s01 * p.jx01 + p.jy01 * z01) + (s23 * p.jx23 + p.jy23 * z23);
        let a = vec2(target.xdd) + F2::new(ax.sum(), -ay.sum());
        let vd = cp.mi0 * F2::splat(a.lo()) + cp.mi1 * F2::splat(a.hi());
        let (vx, vy) = (F2::splat(vd.lo()), F2::splat(vd.hi()));
        let a01 = z01 + cp.yx01 * vx + cp.yy01 * vy;
        let a23 = z23 + cp.yx23 * vx + cp.yy23 * vy;
        (from_lanes(a01, a23), Vector2::new(vd.lo(), vd.hi()))
    }
}
