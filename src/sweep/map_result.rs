//! Everything a map produces: `map.json` (the grid, its axes, every point's sweep decided as
//! `railvib sweep` decides it, the rules in service placed on the axis and compared with the
//! map) and `map.csv` (one line per point and speed: the varied values, the sizes of the
//! flats used, the columns of `sweep.csv` written by the sweep's own row writer, and the
//! point's permissible speed and binding limit).

use super::csv::{csv_header, num, row_cells};
use super::decision::Decision;
use super::error::SweepError;
use super::limits::{LimitKind, Limits};
use super::map::{map_warnings, MapGrid};
use super::result::SweepResult;
use super::row::SpeedRow;
use super::rules::{force_rules, rules_for_axis, BandKind, RuleOnAxis, RuleQuantity, SizeAxis};
use super::vary::{derived_size, flat_size, DerivedSize, VaryValue};
use crate::model::flat::describe_flat;
use crate::params::{Kind, Params};
use serde::{Deserialize, Serialize};
use std::io::{self, Write};

/// Version of the `map.json` / `map.csv` layout.
pub const MAP_FORMAT_VERSION: u32 = 1;

/// One varied parameter as the charts and tables show it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapAxis {
    /// Dotted path (`flats.0.length_m`).
    pub path: String,
    /// The field's label.
    pub label: String,
    /// The field's unit (the values' unit).
    pub unit: String,
    /// `number`, `integer` or `choice`.
    pub kind: String,
    /// The values.
    pub values: Vec<VaryValue>,
    /// The unit charts and tables show (mm for a flat's sizes, else the field's).
    pub display_unit: String,
    /// Displayed value = value × this.
    pub display_scale: f64,
    /// The other size of a varied flat size, derived at every point (see `docs/SWEEP.md`).
    pub derived: Option<DerivedSize>,
}

/// The geometry of one flat at a map point, as the engine resolves it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FlatUsed {
    /// Position in `params.flats`.
    pub index: usize,
    /// Shape.
    pub shape: String,
    /// Depth used (m).
    pub depth_m: f64,
    /// Length used (m).
    pub length_m: f64,
    /// How depth and length were obtained.
    pub note: String,
}

/// One point of the map: its values and its sweep, decided.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapPointResult {
    /// Position in [`MapGrid::points`].
    pub index: usize,
    /// One value per varied parameter.
    pub values: Vec<VaryValue>,
    /// Every flat as used at this point.
    pub flats: Vec<FlatUsed>,
    /// The sweep's decision at this point (flattened: `permissible_speed_km_per_h`,
    /// `binding_limit`, `verdict`, `checks`, …).
    #[serde(flatten)]
    pub decision: Decision,
    /// The sweep's rows, in speed order.
    pub rows: Vec<SpeedRow>,
}

/// A size rule against the map at one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleComparison {
    /// The rule ([`RuleOnAxis::id`]).
    pub rule: String,
    /// The point.
    pub point: usize,
    /// The point's flat in the rule's quantity (m): its length or depth as used.
    pub size_m: f64,
    /// What the rule asks there (`None`: the rule says nothing at this size).
    pub kind: Option<BandKind>,
    /// The rule's speed there, km/h.
    pub rule_speed_km_per_h: Option<f64>,
    /// The rule's words there.
    pub rule_action: String,
    /// railvib's permissible speed at the point.
    pub permissible_speed_km_per_h: Option<f64>,
    /// The limit that binds there.
    pub binding_limit: Option<LimitKind>,
    /// railvib − rule (km/h) when both give a speed.
    pub difference_km_per_h: Option<f64>,
}

/// A detector's force threshold against the map at one point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ForceComparison {
    /// The rule ([`RuleOnAxis::id`]).
    pub rule: String,
    /// The threshold (N).
    pub threshold_n: f64,
    /// The point.
    pub point: usize,
    /// The lowest swept speed at which the peak force (maximum over the seeds) exceeds the
    /// threshold (`None`: at no swept speed).
    pub first_speed_above_km_per_h: Option<f64>,
}

/// Everything a map produces: what `map.json` holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapResult {
    /// Layout version ([`MAP_FORMAT_VERSION`]).
    pub format_version: u32,
    /// The grid: varied parameters, speeds, seeds.
    pub spec: MapGrid,
    /// The varied parameters as shown.
    pub axes: Vec<MapAxis>,
    /// The limits applied at every point.
    pub limits: Limits,
    /// Every point, in [`MapGrid::points`] order.
    pub points: Vec<MapPointResult>,
    /// The rules in service placed on the map: the size rules on a varied flat size (when
    /// one is varied), the detectors' force thresholds on the force axis.
    pub rules: Vec<RuleOnAxis>,
    /// Each size rule against each point.
    pub rule_comparisons: Vec<RuleComparison>,
    /// Each force threshold against each point.
    pub force_comparisons: Vec<ForceComparison>,
    /// The parameters (each point sets its varied values, see `axes[].derived`).
    pub params: Params,
    /// What the reader should know, each once.
    #[serde(default)]
    pub warnings: Vec<String>,
}

fn kind_name(k: Kind) -> &'static str {
    match k {
        Kind::Number => "number",
        Kind::Integer => "integer",
        Kind::Choice => "choice",
    }
}

/// The unit and scale a chart shows a varied field in: mm for a flat's depth, length and
/// edge radius (the unit engineers measure them in), the field's own unit otherwise.
pub fn display_unit(path: &str, unit: &str) -> (String, f64) {
    let flat_mm = path.starts_with("flats.")
        && (path.ends_with(".depth_m")
            || path.ends_with(".length_m")
            || path.ends_with(".edge_radius_m"));
    if flat_mm {
        ("mm".into(), 1e3)
    } else {
        (unit.into(), 1.0)
    }
}

/// The label of a varied field on a chart: the form's label without its note on 0
/// (`Length (0 = from depth)` → `Length`), a flat's with its number (`Flat 1 length`).
pub fn axis_label(path: &str, label: &str) -> String {
    let bare = match label.find(" (0 =") {
        Some(k) => &label[..k],
        None => label,
    };
    match super::vary::flat_index(path) {
        Some(i) => {
            let mut chars = bare.chars();
            let lower = match chars.next() {
                Some(c) => c.to_lowercase().chain(chars).collect::<String>(),
                None => String::new(),
            };
            format!("Flat {} {lower}", i + 1).trim_end().to_string()
        }
        None => bare.to_string(),
    }
}

/// The first varied flat size of the grid: (its position in `vary`, the flat, which size).
fn size_axis(grid: &MapGrid) -> Option<(usize, usize, SizeAxis)> {
    grid.vary.iter().enumerate().find_map(|(k, v)| {
        flat_size(&v.path).map(|(i, field)| {
            (
                k,
                i,
                if field == "length_m" {
                    SizeAxis::Length
                } else {
                    SizeAxis::Depth
                },
            )
        })
    })
}

/// Whether `map.csv` carries the sizes of the flats used (a flat's field or the wheel radius
/// is varied).
fn shows_flats(grid: &MapGrid) -> bool {
    grid.vary
        .iter()
        .any(|v| v.path.starts_with("flats.") || v.path == "vehicle.wheel_radius_m")
}

impl MapResult {
    /// Decides every point's sweep (as `railvib sweep` would: [`SweepResult::new`] on the
    /// point's parameters) and places the rules. `rows[k]` are the rows of point `k` (one
    /// per speed, in speed order; [`super::assemble_map`] gives them).
    pub fn new(
        params: &Params,
        grid: &MapGrid,
        limits: &Limits,
        rows: Vec<Vec<SpeedRow>>,
    ) -> Result<MapResult, SweepError> {
        let points = grid.points();
        if rows.len() != points.len() {
            return Err(SweepError::Rows(format!(
                "{} sets of rows for {} map points",
                rows.len(),
                points.len()
            )));
        }
        let sweep = grid.sweep();
        let mut out = Vec::with_capacity(points.len());
        for (point, rows) in points.iter().zip(rows) {
            let p = grid.point_params(params, point)?;
            let s = SweepResult::new(&p, &sweep, limits, rows)?;
            let flats = p
                .flats
                .iter()
                .enumerate()
                .filter_map(|(index, f)| {
                    describe_flat(f, p.vehicle.wheel_radius_m)
                        .ok()
                        .map(|d| FlatUsed {
                            index,
                            shape: d.shape.into(),
                            depth_m: d.depth_m,
                            length_m: d.length_m,
                            note: d.note,
                        })
                })
                .collect();
            out.push(MapPointResult {
                index: point.index,
                values: point.values.clone(),
                flats,
                decision: s.decision,
                rows: s.rows,
            });
        }
        let paths: Vec<&str> = grid.vary.iter().map(|v| v.path.as_str()).collect();
        let axes = grid
            .vary
            .iter()
            .map(|v| {
                let spec = v.spec();
                let unit = spec.as_ref().map_or("", |s| s.unit);
                let (display_unit, display_scale) = display_unit(&v.path, unit);
                MapAxis {
                    path: v.path.clone(),
                    label: axis_label(&v.path, spec.as_ref().map_or("", |s| s.label)),
                    unit: unit.into(),
                    kind: spec.as_ref().map_or("number", |s| kind_name(s.kind)).into(),
                    values: v.values.clone(),
                    display_unit,
                    display_scale,
                    derived: derived_size(params, &v.path, &paths),
                }
            })
            .collect();
        let mut rules = Vec::new();
        let mut rule_comparisons = Vec::new();
        if let Some((k, flat, size)) = size_axis(grid) {
            let p0 = grid.point_params(params, &points[0])?;
            let size_rules = rules_for_axis(
                &grid.vary[k].path,
                size,
                &p0.flats[flat],
                p0.vehicle.wheel_radius_m,
            );
            for rule in &size_rules {
                for pt in &out {
                    let Some(used) = pt.flats.iter().find(|f| f.index == flat) else {
                        continue;
                    };
                    let size_m = match rule.quantity {
                        RuleQuantity::FlatDepth => used.depth_m,
                        _ => used.length_m,
                    };
                    let band = rule.bands.iter().rev().find(|b| {
                        if b.from_inclusive {
                            size_m >= b.from
                        } else {
                            size_m > b.from
                        }
                    });
                    let permissible = pt.decision.permissible_speed_km_per_h;
                    let rule_speed = band.and_then(|b| b.max_speed_km_per_h);
                    rule_comparisons.push(RuleComparison {
                        rule: rule.id.clone(),
                        point: pt.index,
                        size_m,
                        kind: band.map(|b| b.kind),
                        rule_speed_km_per_h: rule_speed,
                        rule_action: band
                            .map_or("the rule says nothing at this size".into(), |b| {
                                b.action.clone()
                            }),
                        permissible_speed_km_per_h: permissible,
                        binding_limit: pt.decision.binding_limit,
                        difference_km_per_h: match (permissible, rule_speed) {
                            (Some(a), Some(b)) => Some(a - b),
                            _ => None,
                        },
                    });
                }
            }
            rules.extend(size_rules);
        }
        let forces = force_rules();
        let mut force_comparisons = Vec::new();
        for rule in &forces {
            for b in rule.bands.iter().filter(|b| b.from > 0.0) {
                for pt in &out {
                    force_comparisons.push(ForceComparison {
                        rule: rule.id.clone(),
                        threshold_n: b.from,
                        point: pt.index,
                        first_speed_above_km_per_h: pt
                            .rows
                            .iter()
                            .find(|r| r.max.peak_force_n > b.from)
                            .map(|r| r.speed_km_per_h),
                    });
                }
            }
        }
        rules.extend(forces);
        Ok(MapResult {
            format_version: MAP_FORMAT_VERSION,
            spec: grid.clone(),
            axes,
            limits: *limits,
            points: out,
            rules,
            rule_comparisons,
            force_comparisons,
            params: params.clone(),
            warnings: map_warnings(params, grid),
        })
    }

    /// The result as pretty JSON.
    pub fn to_json_pretty(&self) -> String {
        serde_json::to_string_pretty(self).expect("a map result serializes")
    }

    /// `map.json` as the command line writes it: the result with `run_time_s` (wall time of
    /// the whole map, s) and `threads` (workers used) added, keys sorted. The browser's
    /// worker pool writes the same document.
    pub fn to_json_document(&self, run_time_s: f64, threads: usize) -> String {
        let mut json = serde_json::to_value(self).expect("a map result serializes");
        json["run_time_s"] = serde_json::json!(run_time_s);
        json["threads"] = serde_json::json!(threads);
        serde_json::to_string_pretty(&json).expect("a map result serializes")
    }

    /// The columns of `map.csv`: the varied paths; with a flat's field varied, each flat's
    /// `flats.N.depth_used_m, flats.N.length_used_m`; the columns of `sweep.csv`
    /// ([`csv_header`]); `permissible_speed_km_per_h, binding_limit` of the point.
    pub fn csv_header(&self) -> Vec<String> {
        let mut h: Vec<String> = self.spec.vary.iter().map(|v| v.path.clone()).collect();
        if shows_flats(&self.spec) {
            for i in 0..self.params.flats.len() {
                h.push(format!("flats.{i}.depth_used_m"));
                h.push(format!("flats.{i}.length_used_m"));
            }
        }
        h.extend(csv_header());
        h.push("permissible_speed_km_per_h".into());
        h.push("binding_limit".into());
        h
    }

    /// Writes `map.csv`: the header [`MapResult::csv_header`], then one line per point and
    /// speed, point by point.
    pub fn write_csv<W: Write>(&self, out: &mut W) -> io::Result<()> {
        writeln!(out, "{}", self.csv_header().join(","))?;
        let flats = shows_flats(&self.spec);
        for pt in &self.points {
            let mut lead: Vec<String> = pt.values.iter().map(VaryValue::text).collect();
            if flats {
                for i in 0..self.params.flats.len() {
                    match pt.flats.iter().find(|f| f.index == i) {
                        Some(f) => {
                            lead.push(num(f.depth_m));
                            lead.push(num(f.length_m));
                        }
                        None => lead.extend([String::new(), String::new()]),
                    }
                }
            }
            let tail = [
                pt.decision
                    .permissible_speed_km_per_h
                    .map(num)
                    .unwrap_or_default(),
                pt.decision
                    .binding_limit
                    .map(|k| k.key().to_string())
                    .unwrap_or_default(),
            ];
            for (row, check) in pt.rows.iter().zip(&pt.decision.checks) {
                let mut cells = lead.clone();
                cells.extend(row_cells(row, check));
                cells.extend(tail.iter().cloned());
                writeln!(out, "{}", cells.join(","))?;
            }
        }
        Ok(())
    }

    /// `map.csv` as a string.
    pub fn to_csv(&self) -> String {
        let mut v = Vec::new();
        self.write_csv(&mut v).expect("writing to memory");
        String::from_utf8(v).expect("CSV is UTF-8")
    }

    /// One line per point: the values, the permissible speed and the binding limit (what the
    /// command line prints at the end).
    pub fn summary_lines(&self) -> Vec<String> {
        self.points
            .iter()
            .map(|pt| {
                let at = self
                    .axes
                    .iter()
                    .zip(&pt.values)
                    .map(|(a, v)| match v.as_f64() {
                        Some(x) => format!(
                            "{} = {} {}",
                            a.path,
                            num(tidy_display(x * a.display_scale)),
                            a.display_unit
                        ),
                        None => format!("{} = {v}", a.path),
                    })
                    .collect::<Vec<_>>()
                    .join(", ");
                let speed = pt
                    .decision
                    .permissible_speed_km_per_h
                    .map_or("none of the swept speeds".to_string(), |v| {
                        format!("{v} km/h")
                    });
                let binding = match (
                    pt.decision.binding_limit,
                    pt.decision.first_failing_speed_km_per_h,
                ) {
                    (Some(k), Some(v)) => format!("{} binds at {v} km/h", k.label()),
                    _ => "no limit binds (a lower bound: sweep higher)".into(),
                };
                format!("{at}: permissible speed {speed}; {binding}")
            })
            .collect()
    }
}

/// A displayed number without the noise of the scaling (0.06 × 1000 = 60.00000000000001).
fn tidy_display(v: f64) -> f64 {
    format!("{v:.11e}").parse().unwrap_or(v)
}

#[cfg(test)]
mod tests {
    use super::axis_label;

    #[test]
    fn axis_labels_drop_the_forms_note_and_name_the_flat() {
        // The form's label of a flat's length carries a note on 0; a chart's axis names the flat.
        assert_eq!(
            axis_label("flats.0.length_m", "Length (0 = from depth)"),
            "Flat 1 length"
        );
        assert_eq!(axis_label("flats.2.depth_m", "Depth"), "Flat 3 depth");
        assert_eq!(axis_label("vehicle.body_mass_kg", "Body mass"), "Body mass");
        assert_eq!(axis_label("flats.0.length_m", ""), "Flat 1");
    }
}
