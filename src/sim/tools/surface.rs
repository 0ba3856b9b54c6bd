//! Writing surfaces φ(x) = 0 in E³ (Section 7) and their charts.
//!
//! Every surface is a **signed distance**: ‖∇φ‖ = 1, so the paper's f = λ‖∂φ/∂x‖ of eq. (63)
//! is the multiplier itself and n = ∇φ (eq. (62)) points to the pen's side. A surface gives φ,
//! ∇φ and the Hessian H, and a chart (u, v) ↦ X(u, v) with its first and second
//! derivatives, in which planar curves are laid out:
//!
//! | surface | φ(x) | chart |
//! |---|---|---|
//! | plane (table, incline) | n·(x − p) | p + u e1 + v e2 (isometric) |
//! | sphere | ‖x − c‖ − R | azimuthal equidistant at the top (geodesic polar coordinates) |
//! | cylinder, axis ∥ y | ‖P⊥(x − a)‖ − R | unrolled: a − u e_y + R (sin(v/R) e_x + cos(v/R) e_z) (isometric) |
//!
//! e1 is the writer's right (−y) in the surface, e2 = n × e1 points away from the writer, so
//! a planar curve keeps its orientation as seen from above.

use std::fmt::Debug;

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::sim::error::{SimError, require_finite, require_positive};

/// A chart point X(u, v) and its derivatives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartPoint {
    pub x: Vector3<f64>,
    pub xu: Vector3<f64>,
    pub xv: Vector3<f64>,
    pub xuu: Vector3<f64>,
    pub xuv: Vector3<f64>,
    pub xvv: Vector3<f64>,
}

/// φ, n = ∇φ and H = ∇²φ at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceLocal {
    pub phi: f64,
    pub normal: Vector3<f64>,
    pub hessian: Matrix3<f64>,
}

/// φ, n = ∇φ and the curvature term ẋᵀ∇²φ ẋ at one point for one velocity: what the
/// contact force needs at every RK4 stage (see [`Surface::contact_terms`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactTerms {
    pub phi: f64,
    pub normal: Vector3<f64>,
    /// ẋᵀ ∇²φ(x) ẋ [1/s² · m].
    pub curvature: f64,
}

/// One of the surfaces of this module by its type, so that a time loop can be compiled
/// for it (see [`Surface::known`]); `Other` for a surface defined elsewhere.
#[derive(Debug, Clone, Copy)]
pub enum KnownSurface<'a> {
    Plane(&'a Plane),
    Sphere(&'a Sphere),
    Cylinder(&'a Cylinder),
    Other,
}

/// A smooth surface φ(x) = 0 with a chart; φ is a signed distance near the surface.
pub trait Surface: Send + Sync + Debug {
    /// [`ContactTerms`] at x for the velocity ẋ (by default from [`Surface::local`];
    /// the surfaces here write ẋᵀ∇²φẋ out instead of forming ∇²φ).
    fn contact_terms(&self, x: &Vector3<f64>, x_dot: &Vector3<f64>) -> ContactTerms {
        let l = self.local(x);
        ContactTerms {
            phi: l.phi,
            normal: l.normal,
            curvature: x_dot.dot(&(l.hessian * x_dot)),
        }
    }
    /// This surface by its type, when it is one of this module's.
    fn known(&self) -> KnownSurface<'_> {
        KnownSurface::Other
    }
    /// φ(x) [m].
    fn phi(&self, x: &Vector3<f64>) -> f64;
    /// ∇φ(x) (unit).
    fn gradient(&self, x: &Vector3<f64>) -> Vector3<f64>;
    /// ∇²φ(x) [1/m].
    fn hessian(&self, x: &Vector3<f64>) -> Matrix3<f64>;
    /// All three at once (what the contact force needs every RK4 stage).
    fn local(&self, x: &Vector3<f64>) -> SurfaceLocal {
        SurfaceLocal {
            phi: self.phi(x),
            normal: self.gradient(x),
            hessian: self.hessian(x),
        }
    }
    /// X(u, v) and its derivatives.
    fn chart(&self, u: f64, v: f64) -> ChartPoint;
    /// The chart coordinates of (the foot on the surface of) a point near it.
    fn unchart(&self, x: &Vector3<f64>) -> [f64; 2];
}

/// A plane through `origin` with unit normal `normal`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    pub origin: Vector3<f64>,
    pub normal: Vector3<f64>,
    pub e1: Vector3<f64>,
    pub e2: Vector3<f64>,
}

/// A sphere; the chart is centred at its top.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub center: Vector3<f64>,
    pub radius: f64,
}

/// A cylinder with its axis along y through `axis_point`; the chart's origin is the top
/// line's point at y = axis_point.y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cylinder {
    pub axis_point: Vector3<f64>,
    pub radius: f64,
}

/// The writer's right, −y.
const RIGHT: Vector3<f64> = Vector3::new(0.0, -1.0, 0.0);

impl Plane {
    /// The plane through `origin` with normal direction `normal` (normalised here).
    pub fn new(origin: Vector3<f64>, normal: Vector3<f64>) -> Option<Self> {
        let n = normal.try_normalize(1e-12)?;
        let e1 = (RIGHT - n * n.dot(&RIGHT)).try_normalize(1e-6)?;
        let e2 = n.cross(&e1);
        Some(Plane {
            origin,
            normal: n,
            e1,
            e2,
        })
    }
}

impl Surface for Plane {
    #[inline(always)]
    fn contact_terms(&self, x: &Vector3<f64>, _x_dot: &Vector3<f64>) -> ContactTerms {
        ContactTerms {
            phi: self.phi(x),
            normal: self.normal,
            curvature: 0.0,
        }
    }
    fn known(&self) -> KnownSurface<'_> {
        KnownSurface::Plane(self)
    }
    #[inline(always)]
    fn phi(&self, x: &Vector3<f64>) -> f64 {
        self.normal.dot(&(x - self.origin))
    }
    fn gradient(&self, _x: &Vector3<f64>) -> Vector3<f64> {
        self.normal
    }
    fn hessian(&self, _x: &Vector3<f64>) -> Matrix3<f64> {
        Matrix3::zeros()
    }
    fn chart(&self, u: f64, v: f64) -> ChartPoint {
        ChartPoint {
            x: self.origin + self.e1 * u + self.e2 * v,
            xu: self.e1,
            xv: self.e2,
            xuu: Vector3::zeros(),
            xuv: Vector3::zeros(),
            xvv: Vector3::zeros(),
        }
    }
    fn unchart(&self, x: &Vector3<f64>) -> [f64; 2] {
        let d = x - self.origin;
        [d.dot(&self.e1), d.dot(&self.e2)]
    }
}

/// S(τ) = sin s / s, S', S'' with s = √τ, and C(τ) = cos s; C' = −S/2, C'' = −S'/2.
fn sinc_of_square(tau: f64) -> (f64, f64, f64, f64) {
    if tau <= 1.0 {
        // S = Σ (−τ)^k / (2k + 1)!, C = Σ (−τ)^k / (2k)!, S' and S'' term by term;
        // 14 terms are exact to rounding for τ ≤ 1.
        let (mut s, mut s1, mut s2, mut c) = (0.0, 0.0, 0.0, 0.0);
        let mut fact_odd = 1.0; // (2k + 1)!
        let mut fact_even = 1.0; // (2k)!
        for k in 0..14i32 {
            let kf = f64::from(k);
            if k > 0 {
                fact_even *= (2.0 * kf - 1.0) * (2.0 * kf);
                fact_odd *= (2.0 * kf) * (2.0 * kf + 1.0);
            }
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            s += sign * tau.powi(k) / fact_odd;
            c += sign * tau.powi(k) / fact_even;
            if k >= 1 {
                s1 += sign * kf * tau.powi(k - 1) / fact_odd;
            }
            if k >= 2 {
                s2 += sign * kf * (kf - 1.0) * tau.powi(k - 2) / fact_odd;
            }
        }
        (s, s1, s2, c)
    } else {
        let r = tau.sqrt();
        let (sn, cs) = r.sin_cos();
        let s = sn / r;
        let s1 = (r * cs - sn) / (2.0 * r * r * r);
        let s2 = (-r * r * sn - 3.0 * r * cs + 3.0 * sn) / (4.0 * r.powi(5));
        (s, s1, s2, cs)
    }
}

impl Surface for Sphere {
    /// ẋᵀ(I − n nᵀ)ẋ / r.
    #[inline(always)]
    fn contact_terms(&self, x: &Vector3<f64>, x_dot: &Vector3<f64>) -> ContactTerms {
        let d = x - self.center;
        let r = d.norm();
        let n = d / r;
        let vn = n.dot(x_dot);
        ContactTerms {
            phi: r - self.radius,
            normal: n,
            curvature: (x_dot.norm_squared() - vn * vn) / r,
        }
    }
    fn known(&self) -> KnownSurface<'_> {
        KnownSurface::Sphere(self)
    }
    fn phi(&self, x: &Vector3<f64>) -> f64 {
        (x - self.center).norm() - self.radius
    }
    fn gradient(&self, x: &Vector3<f64>) -> Vector3<f64> {
        (x - self.center).normalize()
    }
    fn hessian(&self, x: &Vector3<f64>) -> Matrix3<f64> {
        let d = x - self.center;
        let r = d.norm();
        let n = d / r;
        (Matrix3::identity() - n * n.transpose()) / r
    }
    fn local(&self, x: &Vector3<f64>) -> SurfaceLocal {
        let d = x - self.center;
        let r = d.norm();
        let n = d / r;
        SurfaceLocal {
            phi: r - self.radius,
            normal: n,
            hessian: (Matrix3::identity() - n * n.transpose()) / r,
        }
    }
    fn chart(&self, u: f64, v: f64) -> ChartPoint {
        // w = u e1 + v e2 a tangent vector at the top, s = ‖w‖/R the polar angle:
        // X = c + R cos s e_z + (sin s / s) w = c + R C(τ) e_z + S(τ) w, τ = s².
        let big_r = self.radius;
        let (e1, e2, ez) = (RIGHT, Vector3::x(), Vector3::z());
        let w = e1 * u + e2 * v;
        let tau = (u * u + v * v) / (big_r * big_r);
        let (s, s1, s2, c) = sinc_of_square(tau);
        let (c1, c2) = (-0.5 * s, -0.5 * s1);
        let (tu, tv) = (2.0 * u / (big_r * big_r), 2.0 * v / (big_r * big_r));
        let tuu = 2.0 / (big_r * big_r);
        let d1 = |t: f64, e: Vector3<f64>| ez * (big_r * c1 * t) + w * (s1 * t) + e * s;
        let d2 = |ta: f64, tb: f64, taa: f64, ea: Vector3<f64>, eb: Vector3<f64>| {
            ez * (big_r * (c2 * ta * tb + c1 * taa))
                + w * (s2 * ta * tb + s1 * taa)
                + ea * (s1 * tb)
                + eb * (s1 * ta)
        };
        ChartPoint {
            x: self.center + ez * (big_r * c) + w * s,
            xu: d1(tu, e1),
            xv: d1(tv, e2),
            xuu: d2(tu, tu, tuu, e1, e1),
            xuv: d2(tu, tv, 0.0, e1, e2),
            xvv: d2(tv, tv, tuu, e2, e2),
        }
    }
    fn unchart(&self, x: &Vector3<f64>) -> [f64; 2] {
        let d = (x - self.center).normalize();
        let dt = Vector3::new(d.x, d.y, 0.0);
        let s = dt.norm().atan2(d.z);
        let rho = self.radius * s;
        let m = dt.norm();
        if m < 1e-300 {
            return [0.0, 0.0];
        }
        [rho * dt.dot(&RIGHT) / m, rho * dt.x / m]
    }
}

impl Surface for Cylinder {
    /// ẋᵀ(P⊥ − n nᵀ)ẋ / r with P⊥ the projector across the axis.
    #[inline(always)]
    fn contact_terms(&self, x: &Vector3<f64>, x_dot: &Vector3<f64>) -> ContactTerms {
        let d = x - self.axis_point;
        let r = (d.x * d.x + d.z * d.z).sqrt();
        let n = Vector3::new(d.x, 0.0, d.z) / r;
        let vn = n.dot(x_dot);
        ContactTerms {
            phi: r - self.radius,
            normal: n,
            curvature: (x_dot.x * x_dot.x + x_dot.z * x_dot.z - vn * vn) / r,
        }
    }
    fn known(&self) -> KnownSurface<'_> {
        KnownSurface::Cylinder(self)
    }
    fn phi(&self, x: &Vector3<f64>) -> f64 {
        let d = x - self.axis_point;
        (d.x * d.x + d.z * d.z).sqrt() - self.radius
    }
    fn gradient(&self, x: &Vector3<f64>) -> Vector3<f64> {
        let d = x - self.axis_point;
        Vector3::new(d.x, 0.0, d.z).normalize()
    }
    fn hessian(&self, x: &Vector3<f64>) -> Matrix3<f64> {
        let d = x - self.axis_point;
        let r = (d.x * d.x + d.z * d.z).sqrt();
        let n = Vector3::new(d.x, 0.0, d.z) / r;
        let p_perp = Matrix3::from_diagonal(&Vector3::new(1.0, 0.0, 1.0));
        (p_perp - n * n.transpose()) / r
    }
    fn chart(&self, u: f64, v: f64) -> ChartPoint {
        let big_r = self.radius;
        let (sn, cs) = (v / big_r).sin_cos();
        ChartPoint {
            x: self.axis_point + RIGHT * u + Vector3::new(big_r * sn, 0.0, big_r * cs),
            xu: RIGHT,
            xv: Vector3::new(cs, 0.0, -sn),
            xuu: Vector3::zeros(),
            xuv: Vector3::zeros(),
            xvv: Vector3::new(-sn, 0.0, -cs) / big_r,
        }
    }
    fn unchart(&self, x: &Vector3<f64>) -> [f64; 2] {
        let d = x - self.axis_point;
        [-d.y, self.radius * d.x.atan2(d.z)]
    }
}

/// How a surface is written in a preset (`[surface]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    tag = "kind",
    rename_all = "kebab-case",
    deny_unknown_fields,
    expecting = "a surface table: kind = \"plane\" (origin, normal), \"sphere\" (center, radius) or \"cylinder\" (axis_point, radius)"
)]
pub enum SurfaceSpec {
    /// A plane through `origin` (the chart's origin) with normal `normal` (any length).
    Plane { origin: [f64; 3], normal: [f64; 3] },
    /// A sphere; the chart is centred at its top.
    Sphere { center: [f64; 3], radius: f64 },
    /// A cylinder with its axis along y through `axis_point`; the chart starts on the top
    /// line.
    Cylinder { axis_point: [f64; 3], radius: f64 },
}

/// The names of the built-in placements of docs/handwriting.md.
pub const SURFACE_NAMES: [&str; 4] = ["table", "incline", "sphere", "cylinder"];

impl SurfaceSpec {
    /// Horizontal, 0.45 m below the shoulder.
    pub fn table() -> Self {
        SurfaceSpec::Plane {
            origin: [0.40, 0.0, -0.45],
            normal: [0.0, 0.0, 1.0],
        }
    }
    /// Tilted 30° toward the writer through (0.40, 0, −0.42).
    pub fn incline() -> Self {
        let a = 30f64.to_radians();
        SurfaceSpec::Plane {
            origin: [0.40, 0.0, -0.42],
            normal: [-a.sin(), 0.0, a.cos()],
        }
    }
    /// R = 0.20 m with its top at (0.40, 0, −0.42).
    pub fn sphere() -> Self {
        SurfaceSpec::Sphere {
            center: [0.40, 0.0, -0.62],
            radius: 0.20,
        }
    }
    /// R = 0.15 m, axis ∥ y, top line at z = −0.42 above x = 0.40.
    pub fn cylinder() -> Self {
        SurfaceSpec::Cylinder {
            axis_point: [0.40, 0.0, -0.57],
            radius: 0.15,
        }
    }
    /// A built-in placement by name (see [`SURFACE_NAMES`]).
    pub fn named(name: &str) -> Option<Self> {
        match name {
            "table" => Some(Self::table()),
            "incline" => Some(Self::incline()),
            "sphere" => Some(Self::sphere()),
            "cylinder" => Some(Self::cylinder()),
            _ => None,
        }
    }
    /// The kind, for reports.
    pub fn kind(&self) -> &'static str {
        match self {
            SurfaceSpec::Plane { .. } => "plane",
            SurfaceSpec::Sphere { .. } => "sphere",
            SurfaceSpec::Cylinder { .. } => "cylinder",
        }
    }

    /// Builds the surface, checking every value (fields `surface.*`).
    pub fn build(&self) -> Result<Box<dyn Surface>, SimError> {
        fn vec3(field: &str, v: &[f64; 3]) -> Result<Vector3<f64>, SimError> {
            for (i, x) in v.iter().enumerate() {
                require_finite(&format!("{field}[{i}]"), *x)?;
            }
            Ok(Vector3::from(*v))
        }
        match self {
            SurfaceSpec::Plane { origin, normal } => {
                let p = vec3("surface.origin", origin)?;
                let n = vec3("surface.normal", normal)?;
                if n.norm() < 1e-12 {
                    return Err(SimError::invalid(
                        "surface.normal",
                        n.norm(),
                        "the normal must not be zero",
                    ));
                }
                Plane::new(p, n)
                    .map(|pl| Box::new(pl) as Box<dyn Surface>)
                    .ok_or_else(|| {
                        SimError::invalid(
                            "surface.normal[1]",
                            normal[1],
                            "the plane must not be perpendicular to the y axis (the chart's u axis is the writer's right, −y, in the plane)",
                        )
                    })
            }
            SurfaceSpec::Sphere { center, radius } => Ok(Box::new(Sphere {
                center: vec3("surface.center", center)?,
                radius: require_positive("surface.radius", *radius)?,
            })),
            SurfaceSpec::Cylinder { axis_point, radius } => Ok(Box::new(Cylinder {
                axis_point: vec3("surface.axis_point", axis_point)?,
                radius: require_positive("surface.radius", *radius)?,
            })),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn surfaces() -> Vec<Box<dyn Surface>> {
        SURFACE_NAMES
            .iter()
            .map(|n| SurfaceSpec::named(n).unwrap().build().unwrap())
            .collect()
    }

    fn points_near(s: &dyn Surface) -> Vec<Vector3<f64>> {
        let mut out = Vec::new();
        for i in 0..5 {
            for j in 0..5 {
                let (u, v) = (-0.08 + 0.04 * i as f64, -0.08 + 0.04 * j as f64);
                let c = s.chart(u, v);
                let n = s.gradient(&c.x);
                out.push(
                    c.x + n * (0.003 * (i as f64 - 2.0)) + Vector3::new(0.0, 0.001 * j as f64, 0.0),
                );
            }
        }
        out
    }

    #[test]
    fn contact_terms_are_phi_the_gradient_and_the_hessians_quadratic_form() {
        for s in surfaces() {
            assert!(!matches!(s.known(), KnownSurface::Other), "{s:?}");
            for (k, x) in points_near(s.as_ref()).into_iter().enumerate() {
                let xd = Vector3::new(0.3 - 0.05 * k as f64, 0.2, -0.1 + 0.02 * k as f64);
                let c = s.contact_terms(&x, &xd);
                let l = s.local(&x);
                assert!((c.phi - l.phi).abs() < 1e-15, "{s:?}");
                assert!((c.normal - l.normal).norm() < 1e-15, "{s:?}");
                let want = xd.dot(&(l.hessian * xd));
                assert!(
                    (c.curvature - want).abs() < 1e-13 * (1.0 + want.abs()),
                    "{s:?}: {} vs {want}",
                    c.curvature
                );
            }
        }
    }

    #[test]
    fn gradient_and_hessian_match_finite_differences_and_phi_is_a_distance() {
        let h = 1e-6;
        for s in surfaces() {
            for x in points_near(s.as_ref()) {
                let g = s.gradient(&x);
                let fd = Vector3::from_fn(|i, _| {
                    let mut a = x;
                    let mut b = x;
                    a[i] += h;
                    b[i] -= h;
                    (s.phi(&a) - s.phi(&b)) / (2.0 * h)
                });
                assert!((g - fd).norm() < 1e-8, "{s:?}: {g} vs {fd}");
                assert!((g.norm() - 1.0).abs() < 1e-14);
                let hs = s.hessian(&x);
                let fdh = Matrix3::from_fn(|i, j| {
                    let mut a = x;
                    let mut b = x;
                    a[j] += h;
                    b[j] -= h;
                    (s.gradient(&a)[i] - s.gradient(&b)[i]) / (2.0 * h)
                });
                assert!((hs - fdh).norm() < 1e-6, "{s:?}: {hs} vs {fdh}");
                let l = s.local(&x);
                assert_eq!(l.phi, s.phi(&x));
                assert!((l.normal - g).norm() < 1e-15 && (l.hessian - hs).norm() < 1e-12);
            }
        }
    }

    #[test]
    fn charts_lie_on_their_surfaces_and_their_derivatives_match() {
        let h = 1e-5;
        for s in surfaces() {
            for i in 0..9 {
                for j in 0..9 {
                    let (u, v) = (-0.1 + 0.025 * i as f64, -0.1 + 0.025 * j as f64);
                    let c = s.chart(u, v);
                    assert!(s.phi(&c.x).abs() < 1e-15, "{s:?}: φ = {}", s.phi(&c.x));
                    let du = (s.chart(u + h, v).x - s.chart(u - h, v).x) / (2.0 * h);
                    let dv = (s.chart(u, v + h).x - s.chart(u, v - h).x) / (2.0 * h);
                    assert!(
                        (du - c.xu).norm() < 1e-9 && (dv - c.xv).norm() < 1e-9,
                        "{s:?}"
                    );
                    let duu = (s.chart(u + h, v).xu - s.chart(u - h, v).xu) / (2.0 * h);
                    let duv = (s.chart(u, v + h).xu - s.chart(u, v - h).xu) / (2.0 * h);
                    let dvv = (s.chart(u, v + h).xv - s.chart(u, v - h).xv) / (2.0 * h);
                    assert!((duu - c.xuu).norm() < 1e-7, "{s:?} xuu {duu} vs {}", c.xuu);
                    assert!((duv - c.xuv).norm() < 1e-7, "{s:?} xuv {duv} vs {}", c.xuv);
                    assert!((dvv - c.xvv).norm() < 1e-7, "{s:?} xvv {dvv} vs {}", c.xvv);
                    let back = s.unchart(&c.x);
                    assert!((back[0] - u).abs() < 1e-12 && (back[1] - v).abs() < 1e-12);
                    // e1 × e2 = n at the origin: the chart keeps the orientation.
                    let n = s.gradient(&c.x);
                    assert!(c.xu.cross(&c.xv).dot(&n) > 0.0);
                }
            }
        }
    }

    #[test]
    fn planes_and_the_cylinder_unroll_isometrically() {
        for name in ["table", "incline", "cylinder"] {
            let s = SurfaceSpec::named(name).unwrap().build().unwrap();
            for k in 0..20 {
                let (u, v) = (-0.1 + 0.01 * k as f64, 0.07 - 0.008 * k as f64);
                let c = s.chart(u, v);
                assert!((c.xu.norm() - 1.0).abs() < 1e-14 && (c.xv.norm() - 1.0).abs() < 1e-14);
                assert!(c.xu.dot(&c.xv).abs() < 1e-14, "{name}");
            }
        }
        // The sphere's chart is isometric along the radial lines only.
        let s = SurfaceSpec::sphere().build().unwrap();
        let c = s.chart(0.05, 0.0);
        assert!((c.xu.norm() - 1.0).abs() < 1e-14);
        assert!(c.xv.norm() < 1.0);
    }

    #[test]
    fn the_series_and_the_closed_form_meet() {
        let a = sinc_of_square(1.0);
        let b = sinc_of_square(1.0 + 1e-12);
        for (x, y) in [(a.0, b.0), (a.1, b.1), (a.2, b.2), (a.3, b.3)] {
            assert!((x - y).abs() < 1e-10, "{x} vs {y}");
        }
    }

    #[test]
    fn bad_surfaces_are_refused_with_the_field() {
        let e = SurfaceSpec::Sphere {
            center: [0.0; 3],
            radius: -1.0,
        }
        .build()
        .unwrap_err();
        assert!(e.to_string().contains("surface.radius"), "{e}");
        let e = SurfaceSpec::Plane {
            origin: [0.0, f64::NAN, 0.0],
            normal: [0.0, 0.0, 1.0],
        }
        .build()
        .unwrap_err();
        assert!(e.to_string().contains("surface.origin[1]"), "{e}");
        let e = SurfaceSpec::Plane {
            origin: [0.0; 3],
            normal: [0.0, 0.0, 0.0],
        }
        .build()
        .unwrap_err();
        assert!(e.to_string().contains("surface.normal"), "{e}");
        let e = SurfaceSpec::Plane {
            origin: [0.0; 3],
            normal: [0.0, 1.0, 0.0],
        }
        .build()
        .unwrap_err();
        assert!(e.to_string().contains("surface.normal[1]"), "{e}");
    }
}
