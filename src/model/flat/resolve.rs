//! Resolving a flat's depth, length and edge radius for its shape (the consistency rules of
//! `docs/EXCITATIONS.md`), the refusal when they do not fit, its description for the summary
//! and the page, and the warnings of an `equivalent-dip` no wheel can be cut to.

use super::*;

/// Why a flat's depth, length and edge radius cannot be used: the field to change and why.
#[derive(Debug, Clone, PartialEq)]
pub struct FlatIssue {
    /// Field of the flat the message is about (`depth_m`, `length_m` or `edge_radius_m`).
    pub field: &'static str,
    /// The value given.
    pub value: f64,
    /// What is wrong and what would fit.
    pub message: String,
}

impl fmt::Display for FlatIssue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}: {}", self.field, self.value, self.message)
    }
}

/// Millimetres with a sensible number of digits, for messages.
fn mm(x_m: f64) -> String {
    let v = x_m * 1e3;
    if v.is_nan() || v.abs() >= 1e6 {
        format!("{v:.3e} mm")
    } else if v.abs() >= 10.0 {
        format!("{v:.1} mm")
    } else {
        format!("{v:.3} mm")
    }
}

/// Resolves a flat's depth and length for its shape on a wheel of radius `radius_m`.
///
/// Depth 0 derives the depth from the length, length 0 the length from the depth. When both
/// are given they must fit the shape (within [`LENGTH_TOLERANCE`] on the length): a chord or
/// rounded-edge flat has one free size (its depth fixes its length), a haversine flat cannot
/// be shorter than the chord of its depth (no dip cut into a round wheel is). Otherwise the
/// [`FlatIssue`] names both alternatives; nothing is invented.
pub fn resolve(f: &Flat, radius_m: f64) -> Result<FlatGeometry, FlatIssue> {
    let r_w = radius_m;
    let (d_in, l_in) = (f.depth_m, f.length_m);
    let (has_d, has_l) = (d_in > 0.0, l_in > 0.0);
    if !has_d && !has_l {
        return Err(FlatIssue {
            field: "depth_m",
            value: d_in,
            message: "give the depth, the length or both (both are 0)".into(),
        });
    }
    let wheel = format!("on a wheel of radius {r_w} m");
    let inconsistent = |kind: &str, l_exp: f64, d_for_l: f64, extra: String| FlatIssue {
        field: "length_m",
        value: l_in,
        message: format!(
            "does not fit depth_m = {d_in} for a {kind} flat {wheel}: a {} deep one is {} long \
             and a {} long one is {} deep{extra}. Set length_m = 0 to use the depth \
             (length {}), or depth_m = 0 to use the length (depth {})",
            mm(d_in),
            mm(l_exp),
            mm(l_in),
            mm(d_for_l),
            mm(l_exp),
            mm(d_for_l)
        ),
    };
    let (depth, length, edge, note) = match f.shape {
        FlatShape::Chord => {
            if has_d && has_l {
                let l_exp = chord_length(r_w, d_in);
                if (l_in - l_exp).abs() > LENGTH_TOLERANCE * l_exp {
                    return Err(inconsistent(
                        "chord",
                        l_exp,
                        chord_depth(r_w, l_in),
                        format!(
                            " (a haversine or rounded-edge flat needs at least {})",
                            mm(l_exp)
                        ),
                    ));
                }
                let note = format!(
                    "depth {} given; length {} from the depth (the given {} agrees within {} %)",
                    mm(d_in),
                    mm(l_exp),
                    mm(l_in),
                    LENGTH_TOLERANCE * 100.0
                );
                (d_in, l_exp, 0.0, note)
            } else if has_d {
                let l = chord_length(r_w, d_in);
                let note = format!("depth {} given; length {} = 2√(2Rd − d²)", mm(d_in), mm(l));
                (d_in, l, 0.0, note)
            } else {
                let d = chord_depth(r_w, l_in);
                let note = format!(
                    "length {} given; depth {} = R − √(R² − L²/4)",
                    mm(l_in),
                    mm(d)
                );
                (d, l_in, 0.0, note)
            }
        }
        FlatShape::Haversine => {
            if has_d && has_l {
                let l_min = chord_length(r_w, d_in);
                if l_in < (1.0 - LENGTH_TOLERANCE) * l_min {
                    return Err(FlatIssue {
                        field: "length_m",
                        value: l_in,
                        message: format!(
                            "too short for depth_m = {d_in} {wheel}: a haversine flat {} deep must \
                             be at least {} long (the chord of that depth: no dip cut into a round \
                             wheel is shorter), and a {} long one at most {} deep. Set length_m = 0 \
                             to use Wu & Thompson's L = 4√(R·d) = {}, or depth_m = 0 to use the \
                             length (depth L²/(16R) = {})",
                            mm(d_in),
                            mm(l_min),
                            mm(l_in),
                            mm(chord_depth(r_w, l_in)),
                            mm(haversine_length(r_w, d_in)),
                            mm(haversine_depth(r_w, l_in))
                        ),
                    });
                }
                let note = format!("depth {} and length {} given", mm(d_in), mm(l_in));
                (d_in, l_in, 0.0, note)
            } else if has_d {
                let l = haversine_length(r_w, d_in);
                let note = format!(
                    "depth {} given; length {} = 4√(R·d) (Wu & Thompson 2002)",
                    mm(d_in),
                    mm(l)
                );
                (d_in, l, 0.0, note)
            } else {
                let d = haversine_depth(r_w, l_in);
                let note = format!(
                    "length {} given; depth {} = L²/(16R) (Wu & Thompson 2002)",
                    mm(l_in),
                    mm(d)
                );
                (d, l_in, 0.0, note)
            }
        }
        FlatShape::EquivalentDip => {
            let need = |field: &'static str, value: f64| FlatIssue {
                field,
                value,
                message: "an equivalent-dip flat needs both depth_m and length_m greater than 0 \
                          (they are independent: the dip (d/2)(1 − cos 2πs/L) of the wheel-centre \
                          path over the rolled length L)"
                    .into(),
            };
            if !has_d {
                return Err(need("depth_m", d_in));
            }
            if !has_l {
                return Err(need("length_m", l_in));
            }
            let slope = PI * d_in / l_in;
            if slope > MAX_DIP_SLOPE {
                return Err(FlatIssue {
                    field: "length_m",
                    value: l_in,
                    message: format!(
                        "too short for depth_m = {d_in}: the dip's steepest slope π·d/L = {slope:.2} \
                         exceeds {MAX_DIP_SLOPE} (45°), beyond which a vertical relative \
                         displacement no longer describes a rolling wheel; use length_m ≥ {:.4} m",
                        PI * d_in / MAX_DIP_SLOPE
                    ),
                });
            }
            let note = format!(
                "equivalent dip {} deep over {} of rolling, (d/2)(1 − cos 2πs/L) as given \
                 (Zhai's equivalent irregularity)",
                mm(d_in),
                mm(l_in)
            );
            (d_in, l_in, 0.0, note)
        }
        FlatShape::RoundedEdge => {
            let r = f.edge_radius_m;
            let d_probe = if has_d {
                d_in
            } else {
                rounded_edge_depth(r_w, r, l_in)
            };
            if !(r >= 0.0 && r + d_probe < r_w) || (has_l && l_in >= 2.0 * r_w) {
                return Err(FlatIssue {
                    field: "edge_radius_m",
                    value: r,
                    message: format!(
                        "the edge radius plus the depth must be less than the wheel radius {r_w} m"
                    ),
                });
            }
            if has_d && has_l {
                let l_exp = rounded_edge_length(r_w, r, d_in);
                if (l_in - l_exp).abs() > LENGTH_TOLERANCE * l_exp {
                    let fit = match rounded_edge_radius_for(r_w, d_in, l_in) {
                        Some(r_fit) => format!(
                            " with edge_radius_m = {r} m; this pair fits edge radius r = {r_fit:.4} m"
                        ),
                        None => format!(
                            " with edge_radius_m = {r} m; no edge radius fits this pair (a flat {} \
                             deep is at least {} long, the sharp chord)",
                            mm(d_in),
                            mm(chord_length(r_w, d_in))
                        ),
                    };
                    return Err(inconsistent(
                        "rounded-edge",
                        l_exp,
                        rounded_edge_depth(r_w, r, l_in),
                        fit,
                    ));
                }
                let note = format!(
                    "depth {} given; length {} from the depth and r = {r} m (the given {} agrees within {} %)",
                    mm(d_in),
                    mm(l_exp),
                    mm(l_in),
                    LENGTH_TOLERANCE * 100.0
                );
                (d_in, l_exp, r, note)
            } else if has_d {
                let l = rounded_edge_length(r_w, r, d_in);
                let note = format!(
                    "depth {} given; length {} = 2R·sin β, cos β = 1 − d/(R − r), r = {r} m",
                    mm(d_in),
                    mm(l)
                );
                (d_in, l, r, note)
            } else {
                let d = rounded_edge_depth(r_w, r, l_in);
                let note = format!(
                    "length {} given; depth {} = (R − r)(1 − cos β), sin β = L/(2R), r = {r} m",
                    mm(l_in),
                    mm(d)
                );
                (d, l_in, r, note)
            }
        }
    };
    if length > 0.5 * PI * r_w {
        return Err(FlatIssue {
            field: if has_l { "length_m" } else { "depth_m" },
            value: if has_l { l_in } else { d_in },
            message: format!(
                "the flat would be {} long, more than a quarter of the wheel circumference ({})",
                mm(length),
                mm(0.5 * PI * r_w)
            ),
        });
    }
    let half_angle_rad = match f.shape {
        FlatShape::Haversine | FlatShape::EquivalentDip => 0.5 * length / r_w,
        _ => libm::asin(0.5 * length / r_w),
    };
    Ok(FlatGeometry {
        shape: f.shape,
        radius_m: r_w,
        depth_m: depth,
        length_m: length,
        edge_radius_m: edge,
        angle_rad: f.angle_deg.to_radians(),
        half_angle_rad,
        note,
    })
}

/// What is used for one flat, for the summary and the page.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlatDescription {
    /// Wheelset (1 leads).
    pub wheelset: u32,
    /// Wheel.
    pub side: &'static str,
    /// Shape spelling.
    pub shape: &'static str,
    /// Depth used (m).
    pub depth_m: f64,
    /// Length used (m).
    pub length_m: f64,
    /// Edge radius used (m; 0 unless `rounded-edge`).
    pub edge_radius_m: f64,
    /// Angle of the flat centre (degrees).
    pub angle_deg: f64,
    /// How depth and length were obtained.
    pub note: String,
}

/// Describes what will be used for flat `f` on a wheel of radius `radius_m`, or why it cannot.
pub fn describe_flat(f: &Flat, radius_m: f64) -> Result<FlatDescription, FlatIssue> {
    let g = resolve(f, radius_m)?;
    Ok(FlatDescription {
        wheelset: f.wheelset,
        side: f.side.as_str(),
        shape: f.shape.as_str(),
        depth_m: g.depth_m,
        length_m: g.length_m,
        edge_radius_m: g.edge_radius_m,
        angle_deg: f.angle_deg,
        note: g.note,
    })
}

/// Warnings for flats that are used although no round wheel can be cut to them: an
/// `equivalent-dip` shorter than the chord of its depth (the other shapes refuse such a pair,
/// `validation`). Each names the flat (`flats.<i>`) and gives the same geometric facts as
/// the refusal. Flats that do not resolve are left to `validation`.
pub fn flat_warnings(flats: &[Flat], vehicle: &Vehicle, out: &mut Vec<String>) {
    let r = vehicle.wheel_radius_m;
    if !(r.is_finite() && r > 0.0) {
        return;
    }
    for (i, f) in flats.iter().enumerate() {
        if f.shape != FlatShape::EquivalentDip {
            continue;
        }
        let Ok(g) = resolve(f, r) else { continue };
        let (d, l) = (g.depth_m, g.length_m);
        let l_chord = chord_length(r, d);
        if l < (1.0 - LENGTH_TOLERANCE) * l_chord {
            out.push(format!(
                "flats.{i}: the equivalent dip {} deep over {} cannot be cut into a round wheel \
                 of radius {r} m: a {} long chord is only {} deep, a {} deep chord flat is {} long \
                 and a haversine flat of that depth {} (Wu & Thompson 2002). It is used as given, \
                 as an equivalent relative wheel–rail displacement (Zhai 2020), not as a wheel shape",
                mm(d),
                mm(l),
                mm(l),
                mm(chord_depth(r, l)),
                mm(d),
                mm(l_chord),
                mm(haversine_length(r, d)),
            ));
        }
    }
}
