//! The output channels of a run: their names (stable, documented in docs/MODEL.md §8), units
//! and what each samples from the integrator's state, the selection of the channels a run
//! stores ([`ChannelSelection`], glob patterns such as `body.*,contact.*`), and the sampling
//! itself.

use crate::model::track::TrackKind;
use crate::model::vehicle::{bogie_dof, wheelset_dof, NV};
use crate::params::{Params, Wheel};
use crate::results::Channel;
use crate::solver::run::Stepper;
use crate::solver::system::System;

/// What a channel samples.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Probe {
    Disp(usize),
    Accel(usize),
    BodyPointDisp(f64),
    BodyPointAccel(f64),
    Force(usize),
    RailDisp(usize),
    RailAccel(usize),
    SleeperDisp,
    SleeperAccel,
    BallastDisp,
    BallastAccel,
    Irregularity(usize),
}

/// Which output channels a run samples and stores. The others are neither sampled nor
/// stored; the peaks of the channels tracked at every time step (the car's accelerations and
/// the contact forces) are kept for all of them, selected or not.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum ChannelSelection {
    /// Every channel of the run.
    #[default]
    All,
    /// The channels whose names match at least one of these patterns: `*` stands for any
    /// run of characters (none included), `?` for one character, anything else for itself
    /// (`body.*`, `contact.w?_left.force`, `wheelset1.accel_z`).
    Matching(Vec<String>),
}

/// A channel selection that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ChannelError {
    /// The text holds no pattern, or an empty one between commas.
    #[error("channel selection `{text}`: expected comma-separated channel names or patterns (`*` any characters, `?` one), e.g. `body.*,contact.*`")]
    Empty {
        /// The text as given.
        text: String,
    },
    /// A pattern matches no channel of the run.
    #[error(
        "channel pattern `{pattern}` matches no channel of this run; its channels are: {available}"
    )]
    NoMatch {
        /// The pattern.
        pattern: String,
        /// Every channel name of the run, comma-separated.
        available: String,
    },
}

impl ChannelSelection {
    /// A selection from comma-separated patterns (blanks around each are ignored), as
    /// `railvib run --channels` takes them: `body.*,contact.*`. `*` alone selects all.
    pub fn parse(text: &str) -> Result<ChannelSelection, ChannelError> {
        let patterns: Vec<String> = text.split(',').map(|p| p.trim().to_string()).collect();
        if patterns.iter().any(String::is_empty) {
            return Err(ChannelError::Empty { text: text.into() });
        }
        Ok(ChannelSelection::Matching(patterns))
    }

    /// Exactly the named channels.
    pub fn names(names: &[&str]) -> ChannelSelection {
        ChannelSelection::Matching(names.iter().map(|n| n.to_string()).collect())
    }

    /// This selection and the named channels besides (`All` stays `All`).
    pub fn with_names(self, names: &[&str]) -> ChannelSelection {
        match self {
            ChannelSelection::All => ChannelSelection::All,
            ChannelSelection::Matching(mut p) => {
                p.extend(names.iter().map(|n| n.to_string()));
                ChannelSelection::Matching(p)
            }
        }
    }

    /// Whether the channel `name` is selected.
    pub fn matches(&self, name: &str) -> bool {
        match self {
            ChannelSelection::All => true,
            ChannelSelection::Matching(p) => p.iter().any(|p| glob(p.as_bytes(), name.as_bytes())),
        }
    }

    /// Which of `names` (the channels of a run, [`channel_names`]) are selected, one flag
    /// each; an error names the first pattern that matches none of them, with the list.
    pub fn resolve<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<bool>, ChannelError> {
        if let ChannelSelection::Matching(patterns) = self {
            if let Some(p) = patterns.iter().find(|p| {
                !names
                    .iter()
                    .any(|n| glob(p.as_bytes(), n.as_ref().as_bytes()))
            }) {
                return Err(ChannelError::NoMatch {
                    pattern: p.clone(),
                    available: names
                        .iter()
                        .map(AsRef::as_ref)
                        .collect::<Vec<_>>()
                        .join(", "),
                });
            }
        }
        Ok(names.iter().map(|n| self.matches(n.as_ref())).collect())
    }
}

/// Whether `name` matches `pattern` (`*` any run of bytes, `?` one byte, the rest itself):
/// the greedy matcher with one backtrack point, linear in practice for names this short.
fn glob(pattern: &[u8], name: &[u8]) -> bool {
    let (mut p, mut n) = (0, 0);
    let mut star: Option<(usize, usize)> = None;
    while n < name.len() {
        match pattern.get(p) {
            Some(b'*') => {
                star = Some((p, n));
                p += 1;
            }
            Some(&c) if c == b'?' || c == name[n] => {
                p += 1;
                n += 1;
            }
            _ => match star {
                Some((sp, sn)) => {
                    p = sp + 1;
                    n = sn + 1;
                    star = Some((sp, sn + 1));
                }
                None => return false,
            },
        }
    }
    pattern[p..].iter().all(|&c| c == b'*')
}

/// The names of the channels a run of `params` records ([`crate::solver::simulate`]), in the
/// order of `channels.csv`.
pub fn channel_names(params: &Params) -> Vec<String> {
    channel_list_for(
        TrackKind::kind_for_params(params),
        params.vehicle.bogie_pivot_half_distance_m,
    )
    .into_iter()
    .map(|(name, _, _)| name)
    .collect()
}

pub(crate) fn channel_list(sys: &System) -> Vec<(String, &'static str, Probe)> {
    channel_list_for(sys.track.kind, sys.vehicle.bogie_offset_m[0])
}

/// The channels of a run on a track of `kind` with the bogie pivots at ±`lk` from the centre.
fn channel_list_for(kind: TrackKind, lk: f64) -> Vec<(String, &'static str, Probe)> {
    const MS2: &str = "m/s²";
    const RS2: &str = "rad/s²";
    let mut c: Vec<(String, &'static str, Probe)> = Vec::with_capacity(96);
    c.push(("body.accel_z".into(), MS2, Probe::Accel(0)));
    c.push(("body.accel_roll".into(), RS2, Probe::Accel(1)));
    c.push(("body.accel_pitch".into(), RS2, Probe::Accel(2)));
    c.push((
        "body.accel_z_over_bogie1".into(),
        MS2,
        Probe::BodyPointAccel(lk),
    ));
    c.push((
        "body.accel_z_over_bogie2".into(),
        MS2,
        Probe::BodyPointAccel(-lk),
    ));
    c.push(("body.disp_z".into(), "m", Probe::Disp(0)));
    c.push(("body.disp_roll".into(), "rad", Probe::Disp(1)));
    c.push(("body.disp_pitch".into(), "rad", Probe::Disp(2)));
    c.push((
        "body.disp_z_over_bogie1".into(),
        "m",
        Probe::BodyPointDisp(lk),
    ));
    c.push((
        "body.disp_z_over_bogie2".into(),
        "m",
        Probe::BodyPointDisp(-lk),
    ));
    for i in 0..2 {
        let d = bogie_dof(i);
        let b = format!("bogie{}", i + 1);
        c.push((format!("{b}.accel_z"), MS2, Probe::Accel(d)));
        c.push((format!("{b}.accel_roll"), RS2, Probe::Accel(d + 1)));
        c.push((format!("{b}.accel_pitch"), RS2, Probe::Accel(d + 2)));
        c.push((format!("{b}.disp_z"), "m", Probe::Disp(d)));
        c.push((format!("{b}.disp_roll"), "rad", Probe::Disp(d + 1)));
        c.push((format!("{b}.disp_pitch"), "rad", Probe::Disp(d + 2)));
    }
    for j in 0..4 {
        let d = wheelset_dof(j);
        let b = format!("wheelset{}", j + 1);
        c.push((format!("{b}.accel_z"), MS2, Probe::Accel(d)));
        c.push((format!("{b}.accel_roll"), RS2, Probe::Accel(d + 1)));
        c.push((format!("{b}.disp_z"), "m", Probe::Disp(d)));
        c.push((format!("{b}.disp_roll"), "rad", Probe::Disp(d + 1)));
    }
    for w in Wheel::ALL {
        c.push((
            format!("contact.{}.force", w.label()),
            "N",
            Probe::Force(w.index()),
        ));
    }
    if kind != TrackKind::Rigid {
        for w in Wheel::ALL {
            let l = w.label();
            c.push((format!("rail.{l}.disp_z"), "m", Probe::RailDisp(w.index())));
            c.push((
                format!("rail.{l}.accel_z"),
                MS2,
                Probe::RailAccel(w.index()),
            ));
        }
        c.push(("sleeper.w1_left.disp_z".into(), "m", Probe::SleeperDisp));
        c.push(("sleeper.w1_left.accel_z".into(), MS2, Probe::SleeperAccel));
        c.push(("ballast.w1_left.disp_z".into(), "m", Probe::BallastDisp));
        c.push(("ballast.w1_left.accel_z".into(), MS2, Probe::BallastAccel));
    }
    c.push((
        "irregularity.w1_left.disp_z".into(),
        "m",
        Probe::Irregularity(0),
    ));
    c.push((
        "irregularity.w1_right.disp_z".into(),
        "m",
        Probe::Irregularity(1),
    ));
    c
}

pub(crate) fn record(
    sys: &System,
    probes: &[(String, &'static str, Probe)],
    channels: &mut [Channel],
    s: &Stepper,
    t: f64,
) {
    let (x, a, cs, car_x) = (&s.x, &s.a, &s.contact, s.car_x);
    let xt = &x[NV..];
    let at = &a[NV..];
    let support = sys
        .track
        .nearest_support(0, 0, sys.wheel_window_x(0, car_x));
    for ((_, _, probe), ch) in probes.iter().zip(channels.iter_mut()) {
        let val = match *probe {
            Probe::Disp(i) => x[i],
            Probe::Accel(i) => a[i],
            Probe::BodyPointDisp(off) => x[0] - off * x[2],
            Probe::BodyPointAccel(off) => a[0] - off * a[2],
            Probe::Force(w) => cs.force[w],
            Probe::RailDisp(w) => sys.contact_map(w, car_x).eval(xt),
            Probe::RailAccel(w) => sys.contact_map(w, car_x).eval(at),
            Probe::SleeperDisp => {
                support.map_or(0.0, |(z, p, _)| xt[z] - sys.track.half_gauge_m * xt[p])
            }
            Probe::SleeperAccel => {
                support.map_or(0.0, |(z, p, _)| at[z] - sys.track.half_gauge_m * at[p])
            }
            Probe::BallastDisp => support.map_or(0.0, |(_, _, b)| xt[b]),
            Probe::BallastAccel => support.map_or(0.0, |(_, _, b)| at[b]),
            Probe::Irregularity(side) => {
                sys.excitations.rails[side].deviation_m(sys.wheel_track_x(0, t))
            }
        };
        ch.samples.push(val);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn glob_patterns() {
        // Truth: the rules typed out (`*` any run, none included; `?` one character).
        for (p, n, m) in [
            ("body.*", "body.accel_z", true),
            ("body.*", "body.", true),
            ("body.*", "bogie1.accel_z", false),
            ("*", "x", true),
            ("*.accel_z", "wheelset1.accel_z", true),
            ("*.accel_z", "wheelset1.accel_zz", false),
            ("contact.w?_left.force", "contact.w3_left.force", true),
            ("contact.w?_left.force", "contact.w12_left.force", false),
            ("*w1*force", "contact.w1_left.force", true),
            ("a*b*c", "abxbyc", true),
            ("a*b*c", "abxbycd", false),
            ("wheelset1.accel_z", "wheelset1.accel_z", true),
            ("wheelset1.accel_z", "wheelset1.accel_zx", false),
            ("", "", true),
            ("?", "", false),
        ] {
            assert_eq!(glob(p.as_bytes(), n.as_bytes()), m, "{p} ~ {n}");
        }
    }

    #[test]
    fn selections_parse_resolve_and_refuse() {
        let names = ["body.accel_z", "body.disp_z", "contact.w1_left.force"];
        let s = ChannelSelection::parse(" body.accel*, contact.* ").unwrap();
        assert_eq!(s.resolve(&names).unwrap(), [true, false, true]);
        assert_eq!(
            ChannelSelection::All.resolve(&names).unwrap(),
            [true, true, true]
        );
        assert!(matches!(
            ChannelSelection::parse("body.*,,contact.*"),
            Err(ChannelError::Empty { .. })
        ));
        assert!(ChannelSelection::parse("").is_err());
        let e = ChannelSelection::parse("body.*,rail.*")
            .unwrap()
            .resolve(&names)
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "channel pattern `rail.*` matches no channel of this run; its channels are: \
             body.accel_z, body.disp_z, contact.w1_left.force"
        );
        let more = ChannelSelection::names(&["body.disp_z"]).with_names(&["body.accel_z"]);
        assert_eq!(more.resolve(&names).unwrap(), [true, true, false]);
    }

    #[test]
    fn the_names_follow_the_track() {
        // Truth: docs/MODEL.md §8: rail, sleeper and ballast channels exist on a flexible
        // track only; the irregularity channels close the list.
        let mut p = Params::default();
        let fe = channel_names(&p);
        assert_eq!(fe[0], "body.accel_z");
        assert!(fe.iter().any(|n| n == "rail.w4_right.accel_z"));
        assert_eq!(
            fe.last().map(String::as_str),
            Some("irregularity.w1_right.disp_z")
        );
        p.track.rail_model = crate::params::RailModel::Local;
        assert_eq!(channel_names(&p), fe);
    }
}
