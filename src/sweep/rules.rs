//! Operating rules for wheel flats that railways and regulators publish, as reference lines
//! for the map's charts: limits on a flat's length or depth (some with the speed allowed to
//! the next station or depot) and the force thresholds of wheel impact load detectors. One
//! table, the one source of truth of `map.json`'s `rules` and of the page's reference lines.
//!
//! Each rule cites its document and grades how it was read, as `docs/SWEEP.md` explains:
//! **A** the regulator's own text; **B** a verbatim copy of it published elsewhere; **C** a
//! secondary source (a report, a circular quoting it, a copy of the rules' text) that states
//! the rule and names its document. A rule that could not be read is not here. Numbers are
//! SI: lengths and depths in m, forces in N.
//!
//! Rules give a length or a depth, a map's axis is one of them: [`rules_for_axis`] places each
//! rule on the axis by the varied flat's own shape (a haversine flat of depth d is
//! L = 4·√(R·d) long, a fresh chord flat L = 2·√(2Rd − d²) ≈ √(8Rd)) and says which.

use crate::model::flat::{
    chord_depth, chord_length, haversine_depth, haversine_length, rounded_edge_depth,
    rounded_edge_length,
};
use crate::params::{Flat, FlatShape};
use serde::{Deserialize, Serialize};

/// What a rule bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RuleQuantity {
    /// The flat's length along the tread (m).
    FlatLength,
    /// The flat's depth (m).
    FlatDepth,
    /// The peak vertical wheel–rail force a wheel impact load detector reads (N).
    WheelForce,
}

impl RuleQuantity {
    /// `length`, `depth` or `force`, for labels.
    pub fn noun(self) -> &'static str {
        match self {
            RuleQuantity::FlatLength => "length",
            RuleQuantity::FlatDepth => "depth",
            RuleQuantity::WheelForce => "force",
        }
    }
}

/// What a rule asks in one band of its quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BandKind {
    /// The vehicle may run on as usual (no restriction stated).
    Normal,
    /// The vehicle may run at up to a stated speed (to a stated place).
    SpeedLimit,
    /// An action without a stated speed: taken out of service, out of the train, stopped
    /// for inspection, the wheel replaced.
    Action,
    /// The vehicle must not be moved (except as the rule allows).
    DoNotMove,
    /// The rule sends to another document whose values were not read.
    Unstated,
}

/// One band of a rule: from `from` (exclusive unless `from_inclusive`) up to the next band's
/// `from`, or without end for the last.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RuleBand {
    /// Lower end of the band in the rule's quantity (m or N).
    pub from: f64,
    /// Whether `from` belongs to the band ("2½ in or more") or not ("more than 2 in").
    pub from_inclusive: bool,
    /// What the rule asks there.
    pub kind: BandKind,
    /// The speed allowed, km/h (with [`BandKind::SpeedLimit`]).
    pub max_speed_km_per_h: Option<f64>,
    /// The rule's words, shortened.
    pub action: &'static str,
}

/// One operating rule, with its source and what it assumes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ServiceRule {
    /// Stable key (`ca-passenger-9-1-4`).
    pub id: &'static str,
    /// A short label for a chart's legend.
    pub label: &'static str,
    /// Who sets the rule.
    pub jurisdiction: &'static str,
    /// The document and clause, as cited.
    pub document: &'static str,
    /// Where it was read (`""` when only a catalogue entry was).
    pub url: &'static str,
    /// The vehicles it applies to.
    pub vehicles: &'static str,
    /// What it bounds.
    pub quantity: RuleQuantity,
    /// The bands, in increasing order of `from`.
    pub bands: &'static [RuleBand],
    /// How it was read: `A`, `B`, `B/C` or `C` (see the module's documentation).
    pub confidence: &'static str,
    /// What the grade rests on.
    pub confidence_note: &'static str,
    /// What the rule assumes, and what a comparison with a simulation must keep in mind.
    pub assumes: &'static str,
}

const fn band(
    from: f64,
    from_inclusive: bool,
    kind: BandKind,
    max_speed_km_per_h: Option<f64>,
    action: &'static str,
) -> RuleBand {
    RuleBand {
        from,
        from_inclusive,
        kind,
        max_speed_km_per_h,
        action,
    }
}

const MPH: f64 = 1.609_344;
const KIP_N: f64 = 4_448.221_615_260_5;

/// Every rule, grouped by quantity (lengths, depths, forces).
pub const RULES: &[ServiceRule] = &[
    ServiceRule {
        id: "ca-passenger-9-1-4",
        label: "Canada, passenger cars: out of service above 50.8 mm",
        jurisdiction: "Canada (Transport Canada)",
        document: "Railway Passenger Car Inspection and Safety Rules (TC O-0-26, 8 November 2001), Part II, 9.1(4): a railway company may not place or continue a car in service if a wheel has a slid flat more than 2 inches (50.8 mm) in length",
        url: "https://tc.canada.ca/en/rail-transportation/rules/railway-passenger-car-inspection-safety-rules/part-ii-safety-defects",
        vehicles: "passenger cars",
        quantity: RuleQuantity::FlatLength,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "may be placed or continued in service"),
            band(0.0508, false, BandKind::Action, None, "not placed or continued in service"),
        ],
        confidence: "A",
        confidence_note: "the regulator's own page was read",
        assumes: "a single slid flat, its length measured along the tread; the rule states no speed for the move to the repair point",
    },
    ServiceRule {
        id: "us-cfr-238-303",
        label: "USA, passenger cars: defective from 63.5 mm",
        jurisdiction: "USA (Federal Railroad Administration)",
        document: "49 CFR 238.303(e)(8)(i) (Tier I passenger equipment, exterior calendar day mechanical inspection): a wheel with a single flat spot 2½ inches (63.5 mm) or more in length, or two adjoining spots each 2 inches (50.8 mm) or more, renders the car defective whenever discovered in service; the same lengths for locomotives in 49 CFR 229.75(a)",
        url: "https://www.ecfr.gov/current/title-49/subtitle-B/chapter-II/part-238",
        vehicles: "passenger cars and unpowered vehicles in passenger trains (Tier I)",
        quantity: RuleQuantity::FlatLength,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "conforms"),
            band(0.0635, true, BandKind::Action, None, "defective whenever discovered in service"),
        ],
        confidence: "B",
        confidence_note: "a verbatim copy of the eCFR text published elsewhere (a public mirror of the eCFR; 229.75 from a law mirror) was read, not the eCFR itself",
        assumes: "a single flat spot, its length measured along the tread (two adjoining spots: 50.8 mm each); the section states no speed for moving a defective car",
    },
    ServiceRule {
        id: "se-trafikverket-length",
        label: "Sweden, Trafikverket: out of the train above 60 mm",
        jurisdiction: "Sweden (Trafikverket, the infrastructure manager)",
        document: "Trafikverket's conditions for wheel damage (BVS 1586.68 Banöverbyggnad – Hjulskador – Gränsvärden och krav på åtgärder, consultation edition 2012), as stated by Chalmers (2024), Towards improved regulations and procedures for damaged wheels – Assessment of wheel impact load detectors (report, research.chalmers.se/publication/544204), and Tågföretagen (2012)",
        url: "https://research.chalmers.se/publication/544204",
        vehicles: "every vehicle on Trafikverket's network",
        quantity: RuleQuantity::FlatLength,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "allowed (the permitted length of a flat is 60 mm)"),
            band(0.06, false, BandKind::Action, None, "vehicle taken out of the train, whatever the train speed and axle load"),
        ],
        confidence: "C",
        confidence_note: "a research report by the infrastructure manager's research partners and a trade association's note state it; Trafikverket's current document was not read",
        assumes: "the circumferential length of a tread damage; no speed below the limit is stated",
    },
    ServiceRule {
        id: "au-ntr-412",
        label: "Australia, NTR 412: normal speed below 25 mm",
        jurisdiction: "Australia (ANRP Network Rules)",
        document: "Network Rule NTR 412 Defective running gear, version 3.1 (30 September 2018): with only one flat spot of less than 25 mm length on a wheel tread the vehicle may travel at normal speed; for multiple or larger flat spots, the Train Operating Conditions (TOC) manual applies",
        url: "https://railsafe.org.au/rules-and-procedures/train-working/ntr-412-defective-running-gear?version=current",
        vehicles: "every vehicle on networks that use the ANRP rules",
        quantity: RuleQuantity::FlatLength,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "may travel at normal speed"),
            band(0.025, true, BandKind::Unstated, None, "as the Train Operating Conditions manual requires (its values were not read)"),
        ],
        confidence: "B",
        confidence_note: "the rule's text on the rules publisher's site was read",
        assumes: "one flat spot, its length along the tread",
    },
    ServiceRule {
        id: "in-railway-board-2005",
        label: "India, coaches: detached above 50 mm",
        jurisdiction: "India (Railway Board, Indian Railways)",
        document: "Railway Board policy circular (2005) on permissible wheel flats, 50 mm for coaches and locomotives (60 mm for freight stock), as quoted by Northeast Frontier Railway letter No. Mech/C&W/Maintenance/Pt.IIW-11 of 23 August 2021 (Flat Tyres in Rolling Stock) and South Central Railway Fly Leaf No. 7/2012",
        url: "https://scribd.com/document/657531856/Instructions-on-Flat-tyre",
        vehicles: "coaches and locomotives, broad gauge",
        quantity: RuleQuantity::FlatLength,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "within the permissible limit: the train runs at normal speed"),
            band(0.05, false, BandKind::Action, None, "beyond the limit: the coach is detached at the next station"),
        ],
        confidence: "C",
        confidence_note: "zonal railways' letters quoting the Board's circular were read; the circular itself was not",
        assumes: "the flat's length measured with a tyre-defect gauge at the station; the train reaches it at 30 km/h after a hammering sound (a zonal instruction)",
    },
    ServiceRule {
        id: "gb-br-mt162",
        label: "Great Britain, BR MT/162 (historical): 60 mph to 70 mm, 35 mph to 100 mm",
        jurisdiction: "Great Britain (British Railways Board, CM&EE Department; historical)",
        document: "British Railways Board booklet MT/162, Identification of wheel & tyre tread damage requiring remedial action (1980s), passenger vehicles of 90 mph and above, as quoted by M. House, Flat Coach, Cornwall Railway Society magazine (2010)",
        url: "http://www.cornwallrailwaysociety.org.uk/latest-input--news--old-pictures-etc/24th-november-2019",
        vehicles: "passenger vehicles of 90 mph (145 km/h) and above",
        quantity: RuleQuantity::FlatLength,
        bands: &[
            band(0.03, true, BandKind::Normal, None, "30–50 mm: taken out of service for remedial action by the end of the day"),
            band(0.05, false, BandKind::SpeedLimit, Some(60.0 * MPH), "above 50 mm up to 70 mm: out of service at once, 60 mph"),
            band(0.07, false, BandKind::SpeedLimit, Some(35.0 * MPH), "above 70 mm up to 100 mm: out of service at once, 35 mph"),
            band(0.1, false, BandKind::DoNotMove, None, "above 100 mm: not moved without the regional engineer's approval"),
        ],
        confidence: "C",
        confidence_note: "a railway society's article quoting the booklet was read; a historical rule, not the current one in Great Britain (whose recovery speeds were not read)",
        assumes: "the flat's length; below 30 mm the booklet as quoted states nothing",
    },
    ServiceRule {
        id: "ru-pte-155",
        label: "Russia, PTE 2022 §155: 140 / 100 / 15 / 10 km/h by depth",
        jurisdiction: "Russia (Ministry of Transport)",
        document: "Rules of Technical Operation of Railways (PTE), Order of the Ministry of Transport No. 250 of 23 June 2022, item 155: speed to the destination or the nearest point when a flat is found en route; passenger cars: depth up to 1 mm 140 km/h to the destination station, over 1 up to 2 mm 100 km/h to the nearest maintenance point able to change wheelsets, over 2 up to 6 mm 15 km/h and over 6 up to 12 mm 10 km/h to the nearest station (wheelset replaced), over 12 mm 10 km/h with the wheelset lifted or kept from turning",
        url: "https://kikbot-ai.ru/document-10",
        vehicles: "passenger cars (freight cars: 70 km/h over 1 up to 2 mm)",
        quantity: RuleQuantity::FlatDepth,
        bands: &[
            band(0.0, true, BandKind::SpeedLimit, Some(140.0), "up to 1 mm: 140 km/h to the destination station"),
            band(0.001, false, BandKind::SpeedLimit, Some(100.0), "over 1 up to 2 mm: 100 km/h to the nearest maintenance point"),
            band(0.002, false, BandKind::SpeedLimit, Some(15.0), "over 2 up to 6 mm: 15 km/h to the nearest station"),
            band(0.006, false, BandKind::SpeedLimit, Some(10.0), "over 6 up to 12 mm: 10 km/h to the nearest station"),
            band(0.012, false, BandKind::SpeedLimit, Some(10.0), "over 12 mm: 10 km/h with the wheelset lifted"),
        ],
        confidence: "C",
        confidence_note: "two secondary copies (a copy of the rules' text and a public reference table naming item 155) agree; the official text was not read",
        assumes: "the flat's depth as the car inspector measures it; no dependence on axle load or wheel diameter is stated; no flat is allowed at departure from the formation point",
    },
    ServiceRule {
        id: "gb-nr-sp-trk-0133",
        label: "Network Rail NR/SP/TRK/0133: action above 200 kN",
        jurisdiction: "Great Britain (Network Rail)",
        document: "NR/SP/TRK/0133 Control of Wheel Impact Forces (1 June 2006): mandates the action to be taken when vertical wheel–rail forces exceed 200 kN due to wheel flats or other vehicle irregularities, with four levels of WILD activation",
        url: "https://standards.globalspec.com/std/1472109/nr-sp-trk-0133",
        vehicles: "every vehicle on Network Rail's infrastructure",
        quantity: RuleQuantity::WheelForce,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "no action"),
            band(200_000.0, false, BandKind::Action, None, "action mandated (the four activation levels were not read)"),
        ],
        confidence: "C",
        confidence_note: "the specification's catalogue abstract was read, not the specification",
        assumes: "a wheel impact load detector's peak vertical force per wheel, static load included, over its instrumented zone and with its own filtering",
    },
    ServiceRule {
        id: "se-trafikverket-wild",
        label: "Sweden, Trafikverket: stop above 350 kN",
        jurisdiction: "Sweden (Trafikverket, the infrastructure manager)",
        document: "Trafikverket's alarm limit for wheel impact load detectors, 350 kN: the train must be stopped for visual inspection (BVS 1586.68, consultation edition 2012), as stated by Chalmers (2024), Towards improved regulations and procedures for damaged wheels – Assessment of wheel impact load detectors, and Tågföretagen (2012)",
        url: "https://research.chalmers.se/publication/544204",
        vehicles: "every vehicle on Trafikverket's network",
        quantity: RuleQuantity::WheelForce,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "no alarm"),
            band(350_000.0, false, BandKind::Action, None, "train stopped for visual inspection"),
        ],
        confidence: "C",
        confidence_note: "a research report and a trade association's note state it; Trafikverket's current document was not read",
        assumes: "a wheel impact load detector's measured peak load per wheel, static load included, over its instrumented zone and with its own filtering",
    },
    ServiceRule {
        id: "us-fra-sa-2023-04",
        label: "FRA Safety Advisory 2023-04: 80 / 90 kips",
        jurisdiction: "USA (Federal Railroad Administration; a recommendation)",
        document: "Safety Advisory 2023-04, High-Impact Wheels Causing Damage to Rails and Track Structures, 88 FR 62623–62624 (12 September 2023): wheels with a WILD measurement greater than 80 kips (355.9 kN) should be replaced when in a repair shop, greater than 90 kips (400.3 kN) when found in any other location in service",
        url: "https://www.railwayage.com/safety/fra-high-impact-wheels-causing-damage-to-rails-track-structures/",
        vehicles: "freight cars",
        quantity: RuleQuantity::WheelForce,
        bands: &[
            band(0.0, true, BandKind::Normal, None, "no replacement recommended"),
            band(80.0 * KIP_N, false, BandKind::Action, None, "replace the wheel when in a repair shop"),
            band(90.0 * KIP_N, false, BandKind::Action, None, "replace the wheel wherever found in service"),
        ],
        confidence: "B/C",
        confidence_note: "the Federal Register listing and two reports quoting the advisory's words were read, not the advisory itself",
        assumes: "a wheel impact load detector's peak vertical force per wheel, static load included; guidance, not a regulation; no speed restriction attached",
    },
];

/// The rules that bound a quantity.
pub fn rules_of(quantity: RuleQuantity) -> impl Iterator<Item = &'static ServiceRule> {
    RULES.iter().filter(move |r| r.quantity == quantity)
}

/// A band of a rule placed on a map's axis: its lower end in the axis's quantity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BandOnAxis {
    /// Lower end in the rule's own quantity (m or N).
    pub from: f64,
    /// Lower end on the axis (m of the varied size, or N on a force axis).
    pub from_on_axis: f64,
    /// Whether the lower end belongs to the band.
    pub from_inclusive: bool,
    /// What the rule asks there.
    pub kind: BandKind,
    /// The speed allowed, km/h.
    pub max_speed_km_per_h: Option<f64>,
    /// The rule's words, shortened.
    pub action: String,
}

/// A rule as a map shows it: the rule, its bands on the axis and how they were placed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RuleOnAxis {
    /// [`ServiceRule::id`].
    pub id: String,
    /// [`ServiceRule::label`].
    pub label: String,
    /// [`ServiceRule::jurisdiction`].
    pub jurisdiction: String,
    /// [`ServiceRule::document`].
    pub document: String,
    /// [`ServiceRule::url`].
    pub url: String,
    /// [`ServiceRule::vehicles`].
    pub vehicles: String,
    /// What the rule bounds.
    pub quantity: RuleQuantity,
    /// [`ServiceRule::confidence`].
    pub confidence: String,
    /// [`ServiceRule::confidence_note`].
    pub confidence_note: String,
    /// [`ServiceRule::assumes`].
    pub assumes: String,
    /// The varied path the bands are placed on (`flats.0.length_m`), or `peak_force_n` for
    /// a force rule (drawn on the force charts).
    pub axis: String,
    /// How the rule's quantity was put on the axis (which length↔depth relation, at which
    /// wheel radius), in words.
    pub conversion: String,
    /// The bands on the axis.
    pub bands: Vec<BandOnAxis>,
}

/// Which size of a flat a map's axis is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SizeAxis {
    /// The flat's length (m).
    Length,
    /// The flat's depth (m).
    Depth,
}

fn mm(x: f64) -> String {
    format!("{:.1} mm", x * 1e3)
}

/// The length of a flat of `flat`'s shape with depth `d` on a wheel of radius `r_w`, and the
/// relation used; `None` for an `equivalent-dip` (its sizes are independent).
pub fn length_of_depth(flat: &Flat, r_w: f64, d: f64) -> Option<(f64, &'static str)> {
    match flat.shape {
        FlatShape::Haversine => Some((
            haversine_length(r_w, d),
            "L = 4·√(R·d), a haversine (rounded) flat of that depth (Wu & Thompson 2002)",
        )),
        FlatShape::Chord => Some((
            chord_length(r_w, d),
            "L = 2·√(2Rd − d²) ≈ √(8Rd), a fresh (chord) flat of that depth",
        )),
        FlatShape::RoundedEdge => Some((
            rounded_edge_length(r_w, flat.edge_radius_m, d),
            "L = 2R·sin β, cos β = 1 − d/(R − r), a rounded-edge flat of that depth",
        )),
        FlatShape::EquivalentDip => None,
    }
}

/// The depth of a flat of `flat`'s shape with length `l` on a wheel of radius `r_w`, and the
/// relation used; `None` for an `equivalent-dip`.
pub fn depth_of_length(flat: &Flat, r_w: f64, l: f64) -> Option<(f64, &'static str)> {
    match flat.shape {
        FlatShape::Haversine => Some((
            haversine_depth(r_w, l),
            "d = L²/(16R), a haversine (rounded) flat of that length (Wu & Thompson 2002)",
        )),
        FlatShape::Chord => Some((
            chord_depth(r_w, l),
            "d = R − √(R² − L²/4) ≈ L²/(8R), a fresh (chord) flat of that length",
        )),
        FlatShape::RoundedEdge => Some((
            rounded_edge_depth(r_w, flat.edge_radius_m, l),
            "d = (R − r)(1 − cos β), sin β = L/(2R), a rounded-edge flat of that length",
        )),
        FlatShape::EquivalentDip => None,
    }
}

fn owned(
    rule: &ServiceRule,
    axis: &str,
    conversion: String,
    place: impl Fn(f64) -> f64,
) -> RuleOnAxis {
    RuleOnAxis {
        id: rule.id.into(),
        label: rule.label.into(),
        jurisdiction: rule.jurisdiction.into(),
        document: rule.document.into(),
        url: rule.url.into(),
        vehicles: rule.vehicles.into(),
        quantity: rule.quantity,
        confidence: rule.confidence.into(),
        confidence_note: rule.confidence_note.into(),
        assumes: rule.assumes.into(),
        axis: axis.into(),
        conversion,
        bands: rule
            .bands
            .iter()
            .map(|b| BandOnAxis {
                from: b.from,
                from_on_axis: place(b.from),
                from_inclusive: b.from_inclusive,
                kind: b.kind,
                max_speed_km_per_h: b.max_speed_km_per_h,
                action: b.action.into(),
            })
            .collect(),
    }
}

/// The size rules placed on an axis that is the `size` of `flat` (path `axis`) on a wheel
/// of radius `r_w`: a rule of the axis's own quantity as it stands, a rule of the other one
/// converted by the flat's shape (the relation and the fresh-flat alternative named in
/// `conversion`). An `equivalent-dip` flat takes no rule of the other quantity: its length
/// and depth are independent.
pub fn rules_for_axis(axis: &str, size: SizeAxis, flat: &Flat, r_w: f64) -> Vec<RuleOnAxis> {
    let mut out = Vec::new();
    for rule in RULES {
        let same = matches!(
            (rule.quantity, size),
            (RuleQuantity::FlatLength, SizeAxis::Length)
                | (RuleQuantity::FlatDepth, SizeAxis::Depth)
        );
        match rule.quantity {
            RuleQuantity::WheelForce => continue,
            _ if same => out.push(owned(
                rule,
                axis,
                format!(
                    "the rule's {} as it stands: the flat's {} on this axis",
                    rule.quantity.noun(),
                    rule.quantity.noun()
                ),
                |x| x,
            )),
            RuleQuantity::FlatDepth => {
                let Some((_, relation)) = length_of_depth(flat, r_w, 0.001) else {
                    continue;
                };
                let chord = chord_length(r_w, 0.001);
                let here = length_of_depth(flat, r_w, 0.001).map_or(0.0, |x| x.0);
                let alt = if flat.shape == FlatShape::Chord {
                    format!(
                        "a rounded (haversine) flat of the same depth would be longer, 1 mm ↔ {}",
                        mm(haversine_length(r_w, 0.001))
                    )
                } else {
                    format!(
                        "a fresh (chord) flat of the same depth would be shorter, 1 mm ↔ {} instead of {}",
                        mm(chord),
                        mm(here)
                    )
                };
                out.push(owned(
                    rule,
                    axis,
                    format!("depths placed on the length axis by {relation}, R = {r_w} m; {alt}"),
                    |d| length_of_depth(flat, r_w, d).map_or(f64::NAN, |x| x.0),
                ));
            }
            RuleQuantity::FlatLength => {
                let Some((_, relation)) = depth_of_length(flat, r_w, 0.06) else {
                    continue;
                };
                let here = depth_of_length(flat, r_w, 0.06).map_or(0.0, |x| x.0);
                let alt = if flat.shape == FlatShape::Chord {
                    format!(
                        "a rounded (haversine) flat of the same length would be shallower, 60 mm ↔ {:.2} mm",
                        haversine_depth(r_w, 0.06) * 1e3
                    )
                } else {
                    format!(
                        "a fresh (chord) flat of the same length would be deeper, 60 mm ↔ {:.2} mm instead of {:.2} mm",
                        chord_depth(r_w, 0.06) * 1e3,
                        here * 1e3
                    )
                };
                out.push(owned(
                    rule,
                    axis,
                    format!("lengths placed on the depth axis by {relation}, R = {r_w} m; {alt}"),
                    |l| depth_of_length(flat, r_w, l).map_or(f64::NAN, |x| x.0),
                ));
            }
        }
    }
    out
}

/// The force rules, on a force axis (`peak_force_n`, N, as they stand).
pub fn force_rules() -> Vec<RuleOnAxis> {
    rules_of(RuleQuantity::WheelForce)
        .map(|r| {
            owned(
                r,
                "peak_force_n",
                "the detector's threshold against the model's peak contact force of the flat wheel (unfiltered): indicative".into(),
                |x| x,
            )
        })
        .collect()
}

impl RuleOnAxis {
    /// The band that holds `x` on the axis (`None` below the rule's first band).
    pub fn band_at(&self, x: f64) -> Option<&BandOnAxis> {
        self.bands.iter().rev().find(|b| {
            if b.from_inclusive {
                x >= b.from_on_axis
            } else {
                x > b.from_on_axis
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::Params;

    #[test]
    fn every_rule_is_cited_graded_and_ordered() {
        for r in RULES {
            assert!(!r.document.is_empty() && !r.assumes.is_empty(), "{}", r.id);
            assert!(["A", "B", "B/C", "C"].contains(&r.confidence), "{}", r.id);
            assert!(
                r.bands.windows(2).all(|w| w[0].from < w[1].from),
                "{}",
                r.id
            );
            for b in r.bands {
                assert_eq!(
                    b.kind == BandKind::SpeedLimit,
                    b.max_speed_km_per_h.is_some()
                );
            }
        }
        let ids: Vec<&str> = RULES.iter().map(|r| r.id).collect();
        let mut sorted = ids.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), ids.len());
    }

    #[test]
    fn depth_rules_land_on_a_haversine_length_axis_by_its_relation() {
        // Truth: L = 4·√(R·d) at R = 0.4505 m (Wu & Thompson 2002): 1 mm → 84.90 mm,
        // 2 mm → 120.07 mm; a 60 mm chord is 1.00 mm deep (60²/(8·450.5) = 0.999 mm).
        let p = Params::default();
        let rules = rules_for_axis("flats.0.length_m", SizeAxis::Length, &p.flats[0], 0.4505);
        let ru = rules.iter().find(|r| r.id == "ru-pte-155").unwrap();
        assert!((ru.bands[1].from_on_axis - 0.084_90).abs() < 1e-5);
        assert!((ru.bands[2].from_on_axis - 0.120_07).abs() < 1e-5);
        assert!(ru.conversion.contains("4·√(R·d)") && ru.conversion.contains("60.0 mm"));
        assert_eq!(ru.band_at(0.08).unwrap().max_speed_km_per_h, Some(140.0));
        assert_eq!(ru.band_at(0.1).unwrap().max_speed_km_per_h, Some(100.0));
        let ca = rules.iter().find(|r| r.id == "ca-passenger-9-1-4").unwrap();
        assert_eq!(ca.bands[1].from_on_axis, 0.0508);
        assert_eq!(ca.band_at(0.0508).unwrap().kind, BandKind::Normal);
        assert_eq!(ca.band_at(0.0509).unwrap().kind, BandKind::Action);
        let br = rules.iter().find(|r| r.id == "gb-br-mt162").unwrap();
        assert!(br.band_at(0.02).is_none());
        assert!((br.band_at(0.06).unwrap().max_speed_km_per_h.unwrap() - 96.56).abs() < 0.01);
        // On a depth axis, a 60 mm length of a haversine flat is 60²/(16·450.5) = 0.4994 mm.
        let on_depth = rules_for_axis("flats.0.depth_m", SizeAxis::Depth, &p.flats[0], 0.4505);
        let se = on_depth
            .iter()
            .find(|r| r.id == "se-trafikverket-length")
            .unwrap();
        assert!((se.bands[1].from_on_axis - 0.000_499_4).abs() < 1e-7);
        // An equivalent dip takes no rule of the other quantity.
        let mut dip = p.flats[0].clone();
        dip.shape = FlatShape::EquivalentDip;
        let r = rules_for_axis("flats.0.length_m", SizeAxis::Length, &dip, 0.4505);
        assert!(r.iter().all(|x| x.quantity == RuleQuantity::FlatLength));
        assert_eq!(force_rules().len(), 3);
    }
}
