//! The meridian of a shell of revolution: a chain of analytic segments (straight lines and
//! circular arcs) in the (r, z) half-plane, evaluated exactly at any arc length s.
//!
//! Conventions (those of `docs/shell-theory.md`): psi is the angle of the tangent to the radial
//! direction, dr/ds = cos psi, dz/ds = sin psi; 1/R1 = dpsi/ds (positive when the meridian turns
//! counter-clockwise in the (r, z) plane); 1/R2 = sin(psi)/r. The normal is the tangent turned
//! clockwise, n = (sin psi, -cos psi): for a sphere meridian running counter-clockwise from the
//! south pole to the north pole it points outward, and there 1/R1 = 1/R2 = 1/R > 0. On a
//! cylinder running in +z it points outward (+r).
//!
//! Segments must join with a continuous tangent. Kinks (a slope jump between segments) are
//! rejected in this version with [`CoreError::InvalidGeometry`]; they need a rotation of the
//! dof at the joint and come later.

use crate::error::CoreError;
use std::f64::consts::PI;

/// A point (r, z) of the meridian plane.
pub type Point = [f64; 2];

/// Relative gap between consecutive segments above which they are said not to join.
pub const JOIN_TOLERANCE: f64 = 1e-9;
/// Relative mismatch of an arc's two radii (centre to start, centre to end) that is rejected.
pub const RADIUS_TOLERANCE: f64 = 1e-9;
/// Angle (rad) between tangents at a joint above which the joint is a kink.
pub const KINK_TOLERANCE: f64 = 1e-8;

/// One analytic piece of the meridian.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// Straight line from `start` to `end`.
    Line { start: Point, end: Point },
    /// Circular arc from `start` to `end` around `centre`, counter-clockwise in the (r, z)
    /// plane when `ccw` (then 1/R1 = +1/radius), clockwise otherwise (1/R1 = -1/radius).
    Arc {
        start: Point,
        end: Point,
        centre: Point,
        ccw: bool,
    },
}

impl Segment {
    /// A straight line.
    pub fn line(start: Point, end: Point) -> Self {
        Segment::Line { start, end }
    }

    /// An arc given by its centre and sense.
    pub fn arc(start: Point, end: Point, centre: Point, ccw: bool) -> Self {
        Segment::Arc {
            start,
            end,
            centre,
            ccw,
        }
    }

    /// The minor arc (sweep <= pi) of the given radius and sense through two points.
    ///
    /// Errors: non-finite input, coincident end points, or a radius smaller than half the chord
    /// (the radius does not fit the end points). `segment` is the index reported in the error.
    pub fn arc_with_radius(
        segment: usize,
        start: Point,
        end: Point,
        radius: f64,
        ccw: bool,
    ) -> Result<Self, CoreError> {
        let bad = |reason: String| CoreError::InvalidGeometry { segment, reason };
        if !(start.iter().chain(end.iter()).all(|v| v.is_finite()) && radius.is_finite()) {
            return Err(bad("non-finite coordinates or radius".into()));
        }
        let d = [end[0] - start[0], end[1] - start[1]];
        let chord = d[0].hypot(d[1]);
        if chord == 0.0 {
            return Err(bad("start and end points coincide (zero-length arc)".into()));
        }
        let half = 0.5 * chord;
        if radius <= 0.0 || half > radius * (1.0 + RADIUS_TOLERANCE) {
            return Err(bad(format!(
                "arc radius {radius} does not fit its end points (half chord {half})"
            )));
        }
        let h = (radius * radius - half * half).max(0.0).sqrt();
        let left = [-d[1] / chord, d[0] / chord];
        let sign = if ccw { 1.0 } else { -1.0 };
        let centre = [
            start[0] + 0.5 * d[0] + sign * h * left[0],
            start[1] + 0.5 * d[1] + sign * h * left[1],
        ];
        Ok(Segment::arc(start, end, centre, ccw))
    }

    /// First point.
    pub fn start(&self) -> Point {
        match *self {
            Segment::Line { start, .. } | Segment::Arc { start, .. } => start,
        }
    }

    /// Last point.
    pub fn end(&self) -> Point {
        match *self {
            Segment::Line { end, .. } | Segment::Arc { end, .. } => end,
        }
    }
}

/// Everything the element needs at one meridian station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeridianPoint {
    /// Arc length from the start of the meridian.
    pub s: f64,
    pub r: f64,
    pub z: f64,
    /// Tangent angle to the radial direction (continuous along the meridian).
    pub psi: f64,
    pub cos_psi: f64,
    pub sin_psi: f64,
    /// Meridional curvature 1/R1 = dpsi/ds.
    pub inv_r1: f64,
    /// Circumferential curvature 1/R2 = sin(psi)/r (its limit 1/R1 on the axis).
    pub inv_r2: f64,
    /// d(1/R1)/ds (zero on lines and arcs).
    pub d_inv_r1: f64,
    /// d(1/R2)/ds = cos(psi) (1/R1 - 1/R2)/r (Codazzi); zero on the axis.
    pub d_inv_r2: f64,
}

#[derive(Debug, Clone, Copy)]
enum Kind {
    Line {
        cos: f64,
        sin: f64,
        psi: f64,
    },
    Arc {
        centre: Point,
        radius: f64,
        alpha0: f64,
        sense: f64,
        /// psi = alpha + sense pi/2 + psi_shift (a multiple of 2 pi keeping psi continuous).
        psi_shift: f64,
    },
}

#[derive(Debug, Clone, Copy)]
struct SegmentData {
    kind: Kind,
    start: Point,
    end: Point,
    s0: f64,
    length: f64,
}

/// A validated chain of segments, parametrised by arc length.
#[derive(Debug, Clone)]
pub struct Meridian {
    segments: Vec<Segment>,
    data: Vec<SegmentData>,
    scale: f64,
    /// Tangent jump psi_start(i) - psi_end(i - 1) at the start of each segment (0 for the
    /// first and for smooth joints).
    kinks: Vec<f64>,
}

/// Largest kink (rad): a sharper one folds the meridian back onto itself.
pub const MAX_KINK: f64 = PI - 1e-3;

/// Whether the straight pieces pq and rt meet (cross, touch or overlap), to a length `tol`.
fn pieces_meet(p: Point, q: Point, r: Point, t: Point, tol: f64) -> bool {
    let cross = |a: Point, b: Point, c: Point| {
        let l = (b[0] - a[0]).hypot(b[1] - a[1]);
        // Signed distance of c from the line ab (ab of length l > 0 here).
        ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / l
    };
    let within = |a: Point, b: Point, c: Point| {
        c[0] >= a[0].min(b[0]) - tol
            && c[0] <= a[0].max(b[0]) + tol
            && c[1] >= a[1].min(b[1]) - tol
            && c[1] <= a[1].max(b[1]) + tol
    };
    let (d1, d2, d3, d4) = (
        cross(p, q, r),
        cross(p, q, t),
        cross(r, t, p),
        cross(r, t, q),
    );
    let side = |d: f64| {
        if d > tol {
            1
        } else if d < -tol {
            -1
        } else {
            0
        }
    };
    let (s1, s2, s3, s4) = (side(d1), side(d2), side(d3), side(d4));
    if s1 * s2 < 0 && s3 * s4 < 0 {
        return true;
    }
    (s1 == 0 && within(p, q, r))
        || (s2 == 0 && within(p, q, t))
        || (s3 == 0 && within(r, t, p))
        || (s4 == 0 && within(r, t, q))
}

fn wrap_positive(a: f64) -> f64 {
    // Into (0, 2 pi].
    let t = a.rem_euclid(2.0 * PI);
    if t <= 0.0 {
        2.0 * PI
    } else {
        t
    }
}

impl Meridian {
    /// Validate and parametrise a chain of segments.
    ///
    /// Errors ([`CoreError::InvalidGeometry`] naming the segment): no segments, non-finite
    /// coordinates, coincident end points (zero length), an arc whose centre is not equidistant
    /// from its end points, consecutive segments that do not join (gap above 1e-9 of the
    /// meridian's size), a kink so sharp that the meridian folds back (above [`MAX_KINK`]), a
    /// meridian that crosses to r < 0, one that touches the axis anywhere but at its two ends,
    /// or one that crosses itself. Kinks (slope jumps between segments) are recorded: the mesh
    /// gives the joint two nodes that the model ties together.
    pub fn new(segments: Vec<Segment>) -> Result<Self, CoreError> {
        if segments.is_empty() {
            return Err(CoreError::InvalidGeometry {
                segment: 0,
                reason: "the meridian has no segments".into(),
            });
        }
        let mut scale = 0.0_f64;
        for (i, seg) in segments.iter().enumerate() {
            let mut pts = vec![seg.start(), seg.end()];
            if let Segment::Arc { centre, .. } = seg {
                pts.push(*centre);
            }
            if !pts.iter().flatten().all(|v| v.is_finite()) {
                return Err(CoreError::InvalidGeometry {
                    segment: i,
                    reason: "non-finite coordinates".into(),
                });
            }
            for p in [seg.start(), seg.end()] {
                scale = scale.max(p[0].abs()).max(p[1].abs());
            }
        }
        for (i, seg) in segments.iter().enumerate() {
            let (a, b) = (seg.start(), seg.end());
            let chord = (b[0] - a[0]).hypot(b[1] - a[1]);
            scale = scale.max(chord);
            if chord <= JOIN_TOLERANCE * scale.max(f64::MIN_POSITIVE) {
                return Err(CoreError::InvalidGeometry {
                    segment: i,
                    reason: "start and end points coincide (zero-length segment)".into(),
                });
            }
        }
        let mut data = Vec::with_capacity(segments.len());
        let mut kinks = Vec::with_capacity(segments.len());
        let mut s0 = 0.0;
        let mut prev_end_psi: Option<f64> = None;
        let tol = JOIN_TOLERANCE * scale;
        for (i, seg) in segments.iter().enumerate() {
            let bad = |reason: String| CoreError::InvalidGeometry { segment: i, reason };
            let (start, end) = (seg.start(), seg.end());
            let (kind, length, psi_start, psi_end) = match *seg {
                Segment::Line { .. } => {
                    let d = [end[0] - start[0], end[1] - start[1]];
                    let len = d[0].hypot(d[1]);
                    let mut psi = d[1].atan2(d[0]);
                    if let Some(p) = prev_end_psi {
                        psi += ((p - psi) / (2.0 * PI)).round() * 2.0 * PI;
                    }
                    (
                        Kind::Line {
                            cos: d[0] / len,
                            sin: d[1] / len,
                            psi,
                        },
                        len,
                        psi,
                        psi,
                    )
                }
                Segment::Arc { centre, ccw, .. } => {
                    let ra = (start[0] - centre[0]).hypot(start[1] - centre[1]);
                    let rb = (end[0] - centre[0]).hypot(end[1] - centre[1]);
                    if ra == 0.0 || (ra - rb).abs() > RADIUS_TOLERANCE * ra.max(rb) {
                        return Err(bad(format!(
                            "arc radius does not fit its end points: centre to start {ra}, \
                             centre to end {rb}"
                        )));
                    }
                    let radius = 0.5 * (ra + rb);
                    let alpha0 = (start[1] - centre[1]).atan2(start[0] - centre[0]);
                    let alpha1 = (end[1] - centre[1]).atan2(end[0] - centre[0]);
                    let sense = if ccw { 1.0 } else { -1.0 };
                    let sweep = if ccw {
                        wrap_positive(alpha1 - alpha0)
                    } else {
                        -wrap_positive(alpha0 - alpha1)
                    };
                    let len = sweep.abs() * radius;
                    let psi0 = alpha0 + sense * 0.5 * PI;
                    let shift = match prev_end_psi {
                        Some(p) => ((p - psi0) / (2.0 * PI)).round() * 2.0 * PI,
                        None => 0.0,
                    };
                    // Lowest r on the arc: at alpha = pi (mod 2 pi) if the sweep passes it.
                    let (lo, hi) = if ccw {
                        (alpha0, alpha0 + sweep)
                    } else {
                        (alpha0 + sweep, alpha0)
                    };
                    let k = ((lo - PI) / (2.0 * PI)).ceil();
                    let a_pi = PI + k * 2.0 * PI;
                    if a_pi > lo && a_pi < hi {
                        let rmin = centre[0] - radius;
                        if rmin < -tol {
                            return Err(bad(format!(
                                "the arc crosses the axis (reaches r = {rmin})"
                            )));
                        }
                        if rmin <= tol && (a_pi - lo) * radius > tol && (hi - a_pi) * radius > tol {
                            return Err(bad(
                                "the arc touches the axis inside the meridian; poles are \
                                 allowed only at the two ends"
                                    .into(),
                            ));
                        }
                    }
                    (
                        Kind::Arc {
                            centre,
                            radius,
                            alpha0,
                            sense,
                            psi_shift: shift,
                        },
                        len,
                        psi0 + shift,
                        psi0 + shift + sweep,
                    )
                }
            };
            for p in [start, end] {
                if p[0] < -tol {
                    return Err(bad(format!("point ({}, {}) has r < 0", p[0], p[1])));
                }
            }
            if i > 0 {
                let prev: &SegmentData = &data[i - 1];
                let gap = (start[0] - prev.end[0]).hypot(start[1] - prev.end[1]);
                if gap > tol {
                    return Err(bad(format!(
                        "does not join segment {}: gap {gap:.3e} between ({}, {}) and ({}, {})",
                        i - 1,
                        prev.end[0],
                        prev.end[1],
                        start[0],
                        start[1]
                    )));
                }
                let jump = psi_start - prev_end_psi.unwrap_or(psi_start);
                if jump.abs() > MAX_KINK {
                    return Err(bad(format!(
                        "kink of {jump:.6} rad to segment {}: the meridian folds back onto itself",
                        i - 1
                    )));
                }
                kinks.push(if jump.abs() > KINK_TOLERANCE {
                    jump
                } else {
                    0.0
                });
                if start[0].abs() <= tol {
                    return Err(bad(
                        "the joint with the previous segment lies on the axis; poles are allowed \
                         only at the two ends of the meridian"
                            .into(),
                    ));
                }
            }
            if i == 0 {
                kinks.push(0.0);
            }
            data.push(SegmentData {
                kind,
                start,
                end,
                s0,
                length,
            });
            s0 += length;
            prev_end_psi = Some(psi_end);
        }
        let meridian = Self {
            segments,
            data,
            scale,
            kinks,
        };
        meridian.check_self_intersection()?;
        Ok(meridian)
    }

    /// Reject a meridian that crosses itself: non-adjacent pieces of a fine polyline through
    /// the exact geometry must not intersect.
    fn check_self_intersection(&self) -> Result<(), CoreError> {
        const PER_SEGMENT: usize = 48;
        let total = self.length();
        let mut pts: Vec<(Point, usize)> = Vec::new();
        for i in 0..self.n_segments() {
            let (a, b) = self.segment_range(i);
            for k in 0..=PER_SEGMENT {
                if i > 0 && k == 0 {
                    continue;
                }
                let s = a + (b - a) * k as f64 / PER_SEGMENT as f64;
                let p = self.eval_in_segment(i, s);
                pts.push(([p.r, p.z], i));
            }
        }
        let tol = 1e-10 * total;
        for i in 0..pts.len() - 1 {
            for j in (i + 2)..pts.len() - 1 {
                let closed = i == 0 && j + 2 == pts.len();
                let (p, q, r, t) = (pts[i].0, pts[i + 1].0, pts[j].0, pts[j + 1].0);
                if !closed && pieces_meet(p, q, r, t, tol) {
                    return Err(CoreError::InvalidGeometry {
                        segment: pts[j].1,
                        reason: format!(
                            "the meridian crosses itself (segment {} meets segment {} near \
                             r = {:.6}, z = {:.6})",
                            pts[j].1, pts[i].1, r[0], r[1]
                        ),
                    });
                }
            }
        }
        Ok(())
    }

    /// Tangent jump (rad) at the start of segment `i`: psi_start(i) - psi_end(i - 1); 0 for
    /// the first segment and for smooth joints.
    pub fn kink(&self, i: usize) -> f64 {
        self.kinks[i]
    }

    /// The segments as given.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Number of segments.
    pub fn n_segments(&self) -> usize {
        self.data.len()
    }

    /// Total arc length.
    pub fn length(&self) -> f64 {
        let d = self.data.last().expect("validated: at least one segment");
        d.s0 + d.length
    }

    /// Arc-length range (s_start, s_end) of segment `i`.
    pub fn segment_range(&self, i: usize) -> (f64, f64) {
        let d = &self.data[i];
        (d.s0, d.s0 + d.length)
    }

    /// Size of the meridian (largest coordinate or chord): the scale of the tolerances.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// Whether a radius counts as zero (on the axis) for this meridian.
    pub fn on_axis(&self, r: f64) -> bool {
        r.abs() <= JOIN_TOLERANCE * self.scale
    }

    /// The segment holding arc length `s` (the earlier one at a joint; clamped to the ends).
    pub fn segment_at(&self, s: f64) -> usize {
        for (i, d) in self.data.iter().enumerate() {
            if s <= d.s0 + d.length {
                return i;
            }
        }
        self.data.len() - 1
    }

    /// Evaluate at arc length `s`.
    pub fn eval(&self, s: f64) -> MeridianPoint {
        self.eval_in_segment(self.segment_at(s), s)
    }

    /// Evaluate at arc length `s` (measured from the start of the meridian) with the formula of
    /// segment `i` (elements evaluate inside their own segment, so a joint gets each side's
    /// curvature). The segment's end points are returned exactly at its two ends.
    pub fn eval_in_segment(&self, i: usize, s: f64) -> MeridianPoint {
        let d = &self.data[i];
        let t = s - d.s0;
        let (r, z, psi, cos_psi, sin_psi, inv_r1) = match d.kind {
            Kind::Line { cos, sin, psi } => {
                let (r, z) = if t == 0.0 {
                    (d.start[0], d.start[1])
                } else if t == d.length {
                    (d.end[0], d.end[1])
                } else {
                    (d.start[0] + t * cos, d.start[1] + t * sin)
                };
                (r, z, psi, cos, sin, 0.0)
            }
            Kind::Arc {
                centre,
                radius,
                alpha0,
                sense,
                psi_shift,
            } => {
                let alpha = alpha0 + sense * t / radius;
                let (sa, ca) = alpha.sin_cos();
                let (r, z) = if t == 0.0 {
                    (d.start[0], d.start[1])
                } else if t == d.length {
                    (d.end[0], d.end[1])
                } else {
                    (centre[0] + radius * ca, centre[1] + radius * sa)
                };
                let psi = alpha + sense * 0.5 * PI + psi_shift;
                // cos psi = -sense sin alpha, sin psi = sense cos alpha.
                (r, z, psi, -sense * sa, sense * ca, sense / radius)
            }
        };
        let (inv_r2, d_inv_r2) = if self.on_axis(r) {
            (inv_r1, 0.0)
        } else {
            let k2 = sin_psi / r;
            (k2, cos_psi * (inv_r1 - k2) / r)
        };
        MeridianPoint {
            s,
            r,
            z,
            psi,
            cos_psi,
            sin_psi,
            inv_r1,
            inv_r2,
            d_inv_r1: 0.0,
            d_inv_r2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
    }

    #[test]
    fn line_then_arc_is_exact_and_smooth() {
        // Cylinder wall r = 1 from z = 0 to 1, then a quarter circle turning inward (ccw) to
        // the point (0.5, 1.5) with centre (0.5, 1).
        let m = Meridian::new(vec![
            Segment::line([1.0, 0.0], [1.0, 1.0]),
            Segment::arc([1.0, 1.0], [0.5, 1.5], [0.5, 1.0], true),
        ])
        .unwrap();
        // Round-off tolerances (1e-14): the formulas are closed form.
        assert!(close(m.length(), 1.0 + 0.5 * PI * 0.5, 1e-14));
        let p = m.eval(0.5);
        assert!(close(p.r, 1.0, 1e-14) && close(p.z, 0.5, 1e-14));
        assert!(close(p.psi, 0.5 * PI, 1e-14) && p.inv_r1 == 0.0);
        assert!(close(p.inv_r2, 1.0, 1e-14));
        let s_mid = 1.0 + 0.25 * PI * 0.5;
        let q = m.eval(s_mid);
        let a = 0.25 * PI;
        assert!(close(q.r, 0.5 + 0.5 * a.cos(), 1e-14));
        assert!(close(q.z, 1.0 + 0.5 * a.sin(), 1e-14));
        assert!(close(q.psi, 0.75 * PI, 1e-14));
        assert!(close(q.inv_r1, 2.0, 1e-14));
        assert!(close(q.inv_r2, q.psi.sin() / q.r, 1e-14));
        // dr/ds = cos psi, dz/ds = sin psi, dpsi/ds = 1/R1 and the Codazzi d(1/R2)/ds, by
        // central differences (step 1e-5: truncation ~1e-10, tolerance 1e-8).
        let hstep = 1e-5;
        let (a1, b1) = (
            m.eval_in_segment(1, s_mid - hstep),
            m.eval_in_segment(1, s_mid + hstep),
        );
        assert!(close((b1.r - a1.r) / (2.0 * hstep), q.cos_psi, 1e-8));
        assert!(close((b1.z - a1.z) / (2.0 * hstep), q.sin_psi, 1e-8));
        assert!(close((b1.psi - a1.psi) / (2.0 * hstep), q.inv_r1, 1e-8));
        assert!(close(
            (b1.inv_r2 - a1.inv_r2) / (2.0 * hstep),
            q.d_inv_r2,
            1e-8
        ));
        // Tangent continuous at the joint, curvature jumps.
        let (j0, j1) = (m.eval_in_segment(0, 1.0), m.eval_in_segment(1, 1.0));
        assert!(close(j0.psi, j1.psi, 1e-14));
        assert_eq!(j0.inv_r1, 0.0);
        assert!(close(j1.inv_r1, 2.0, 1e-14));
    }

    #[test]
    fn sphere_meridian_and_normal_convention() {
        let m = Meridian::new(vec![Segment::arc(
            [0.0, -1.0],
            [0.0, 1.0],
            [0.0, 0.0],
            true,
        )])
        .unwrap();
        assert!(close(m.length(), PI, 1e-14));
        let south = m.eval(0.0);
        assert_eq!((south.r, south.z), (0.0, -1.0));
        assert!(close(south.psi, 0.0, 1e-14));
        assert_eq!(south.inv_r2, south.inv_r1);
        let eq = m.eval(0.5 * PI);
        // Normal (sin psi, -cos psi) = (1, 0): outward at the equator.
        assert!(close(eq.sin_psi, 1.0, 1e-14) && close(eq.cos_psi, 0.0, 1e-14));
        assert!(close(eq.inv_r1, 1.0, 1e-14) && close(eq.inv_r2, 1.0, 1e-14));
        let north = m.eval(PI);
        assert_eq!((north.r, north.z), (0.0, 1.0));
        assert!(close(north.psi, PI, 1e-14));
        // Radius form of the same half circle.
        let s = Segment::arc_with_radius(0, [1.0, 0.0], [0.0, 1.0], 1.0, true).unwrap();
        if let Segment::Arc { centre, .. } = s {
            assert!(close(centre[0], 0.0, 1e-14) && close(centre[1], 0.0, 1e-14));
        }
        let s = Segment::arc_with_radius(0, [1.0, 0.0], [0.0, 1.0], 1.0, false).unwrap();
        if let Segment::Arc { centre, .. } = s {
            assert!(close(centre[0], 1.0, 1e-14) && close(centre[1], 1.0, 1e-14));
        }
    }

    fn reason(e: CoreError) -> (usize, String) {
        match e {
            CoreError::InvalidGeometry { segment, reason } => (segment, reason),
            other => panic!("unexpected error {other:?}"),
        }
    }

    #[test]
    fn rejects_degenerate_meridians() {
        let l = Segment::line;
        let (i, r) = reason(Meridian::new(vec![l([1.0, 0.0], [1.0, 0.0])]).unwrap_err());
        assert!(i == 0 && r.contains("zero-length"), "{r}");
        let (_, r) = reason(Meridian::new(vec![l([1.0, f64::NAN], [1.0, 1.0])]).unwrap_err());
        assert!(r.contains("non-finite"), "{r}");
        let (i, r) = reason(
            Meridian::new(vec![
                l([1.0, 0.0], [1.0, 1.0]),
                l([1.0, 1.0 + 1e-6], [1.0, 2.0]),
            ])
            .unwrap_err(),
        );
        assert!(i == 1 && r.contains("does not join"), "{r}");
        let (i, r) = reason(
            Meridian::new(vec![
                l([1.0, 0.0], [1.0, 1.0]),
                Segment::arc([1.0, 1.0], [0.0, 2.0], [0.5, 1.0], true),
            ])
            .unwrap_err(),
        );
        assert!(i == 1 && r.contains("radius does not fit"), "{r}");
        let (_, r) =
            reason(Segment::arc_with_radius(3, [0.0, 0.0], [3.0, 0.0], 1.0, true).unwrap_err());
        assert!(r.contains("does not fit"), "{r}");
        // A 45 degree kink is recorded; a fold back onto the previous segment is rejected.
        let m = Meridian::new(vec![l([1.0, 0.0], [1.0, 1.0]), l([1.0, 1.0], [2.0, 2.0])]).unwrap();
        assert_eq!(m.kink(0), 0.0);
        assert!((m.kink(1) + std::f64::consts::FRAC_PI_4).abs() < 1e-15);
        let (i, r) = reason(
            Meridian::new(vec![l([1.0, 0.0], [1.0, 1.0]), l([1.0, 1.0], [1.0, 0.5])]).unwrap_err(),
        );
        assert!(i == 1 && r.contains("folds back"), "{r}");
        // A meridian that crosses itself.
        let (i, r) = reason(
            Meridian::new(vec![
                l([1.0, 0.0], [1.0, 2.0]),
                l([1.0, 2.0], [2.0, 1.0]),
                l([2.0, 1.0], [0.5, 1.0]),
            ])
            .unwrap_err(),
        );
        assert!(i == 2 && r.contains("crosses itself"), "{r}");
        let (_, r) = reason(Meridian::new(vec![l([1.0, 0.0], [-1.0, 0.0])]).unwrap_err());
        assert!(r.contains("r < 0"), "{r}");
        let (_, r) = reason(
            Meridian::new(vec![Segment::arc(
                [0.5, -1.0],
                [0.5, 1.0],
                [0.5, 0.0],
                false,
            )])
            .unwrap_err(),
        );
        assert!(r.contains("crosses the axis"), "{r}");
        let (_, r) = reason(Meridian::new(vec![]).unwrap_err());
        assert!(r.contains("no segments"), "{r}");
    }
}
