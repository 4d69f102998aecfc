//! `channels.csv`, the one writer of a run's channels for the command line (`railvib run`)
//! and the page's download: a header `time_s,<channel>,…`, then one line per output sample.
//! Every number, the time included, is the shortest decimal text that reads back as the same
//! f64 (zmij, docs/MODEL.md §8): plain decimals from 1e-5 up to 1e16 (`0.0015`,
//! `61573.25`, `2.0`, `0.0`), exponent form outside (`1.5e-7`, `2.5e+16`).

use crate::results::RunResult;
use std::io::{self, Write};

/// Bytes gathered before they are handed to the writer.
const CHUNK: usize = 1 << 16;

/// Writes the table of `time_s` and the `columns` (`(name, samples)`, each as long as
/// `time_s`).
pub fn write_channels_csv<W: Write>(
    out: &mut W,
    time_s: &[f64],
    columns: &[(&str, &[f64])],
) -> io::Result<()> {
    if let Some((name, c)) = columns.iter().find(|(_, c)| c.len() != time_s.len()) {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!(
                "channel {name} has {} samples for {} times",
                c.len(),
                time_s.len()
            ),
        ));
    }
    let mut line = Vec::with_capacity(CHUNK + 32 * (columns.len() + 1));
    line.extend_from_slice(b"time_s");
    for (name, _) in columns {
        line.push(b',');
        line.extend_from_slice(name.as_bytes());
    }
    line.push(b'\n');
    let mut number = zmij::Buffer::new();
    for (i, t) in time_s.iter().enumerate() {
        line.extend_from_slice(number.format(*t).as_bytes());
        for (_, c) in columns {
            line.push(b',');
            line.extend_from_slice(number.format(c[i]).as_bytes());
        }
        line.push(b'\n');
        if line.len() >= CHUNK {
            out.write_all(&line)?;
            line.clear();
        }
    }
    out.write_all(&line)
}

/// Writes the header line of channels.csv: `time_s` and the column names (the table of
/// [`write_channels_csv`] in parts, for a writer fed while the run goes on).
pub fn write_csv_header<W: Write>(out: &mut W, names: &[&str]) -> io::Result<()> {
    let mut line = Vec::with_capacity(32 * (names.len() + 1));
    line.extend_from_slice(b"time_s");
    for name in names {
        line.push(b',');
        line.extend_from_slice(name.as_bytes());
    }
    line.push(b'\n');
    out.write_all(&line)
}

/// Writes lines of channels.csv from `rows`, row by row `width` numbers (the time first), in
/// the text of [`write_channels_csv`]. A last row shorter than `width` is refused.
pub fn write_csv_rows<W: Write>(out: &mut W, rows: &[f64], width: usize) -> io::Result<()> {
    if width == 0 || rows.len() % width != 0 {
        return Err(io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{} numbers are no whole rows of {width}", rows.len()),
        ));
    }
    let mut line = Vec::with_capacity(CHUNK + 32 * width);
    let mut number = zmij::Buffer::new();
    for row in rows.chunks_exact(width) {
        line.extend_from_slice(number.format(row[0]).as_bytes());
        for v in &row[1..] {
            line.push(b',');
            line.extend_from_slice(number.format(*v).as_bytes());
        }
        line.push(b'\n');
        if line.len() >= CHUNK {
            out.write_all(&line)?;
            line.clear();
        }
    }
    out.write_all(&line)
}

/// Writes every channel of a run.
pub fn write_run_csv<W: Write>(out: &mut W, r: &RunResult) -> io::Result<()> {
    let columns: Vec<(&str, &[f64])> = r
        .channels
        .iter()
        .map(|c| (c.name.as_str(), c.samples.as_slice()))
        .collect();
    write_channels_csv(out, &r.time_s, &columns)
}

/// `channels.csv` of `time_s` and `columns` as a string.
pub fn channels_csv(time_s: &[f64], columns: &[(&str, &[f64])]) -> io::Result<String> {
    let mut v = Vec::with_capacity(22 * (columns.len() + 1) * time_s.len() + 64);
    write_channels_csv(&mut v, time_s, columns)?;
    Ok(String::from_utf8(v).expect("CSV is UTF-8"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_has_the_header_and_one_line_per_sample() {
        // Truth: the format stated above, typed out.
        let text = channels_csv(
            &[0.0, 0.5, 7.500000000000001e-5],
            &[
                ("a", &[1.5e-3, -2.0, 1.25e-7]),
                ("b", &[0.0, 61573.25, -3.0e20]),
            ],
        )
        .unwrap();
        assert_eq!(
            text,
            "time_s,a,b\n0.0,0.0015,0.0\n0.5,-2.0,61573.25\n\
             0.00007500000000000001,1.25e-7,-3e+20\n"
        );
        assert!(channels_csv(&[0.0], &[("a", &[1.0, 2.0])]).is_err());
    }

    /// Truth: [`write_channels_csv`]. The table written in parts (the header, then the rows
    /// in blocks of uneven lengths) is the same text.
    #[test]
    fn the_table_in_parts_is_the_same_text() {
        let time: Vec<f64> = (0..700).map(|i| i as f64 * 2.5e-5).collect();
        let a: Vec<f64> = time
            .iter()
            .map(|t| ((t * 3.7e4).fract() - 0.5) * 1e-4)
            .collect();
        let b: Vec<f64> = time.iter().map(|t| 61573.25 + t * 1e9).collect();
        let columns = [("a", a.as_slice()), ("b", b.as_slice())];
        let whole = channels_csv(&time, &columns).unwrap();
        let mut parts = Vec::new();
        write_csv_header(&mut parts, &["a", "b"]).unwrap();
        let mut from = 0;
        for len in [1, 0, 250, 449] {
            let rows: Vec<f64> = (from..from + len)
                .flat_map(|i| [time[i], a[i], b[i]])
                .collect();
            write_csv_rows(&mut parts, &rows, 3).unwrap();
            from += len;
        }
        assert_eq!(from, time.len());
        assert_eq!(String::from_utf8(parts).unwrap(), whole);
        assert!(write_csv_rows(&mut Vec::new(), &[1.0, 2.0], 3).is_err());
        assert!(write_csv_rows(&mut Vec::new(), &[], 0).is_err());
    }

    /// Truth: the numbers themselves. Every value written reads back (Rust's correctly
    /// rounded `f64::from_str`) as the same bits, over magnitudes from subnormal to 1e300,
    /// both signs, the times of a 2.5e-5 s step and values one unit in the last place apart.
    #[test]
    fn every_number_reads_back_bit_identical() {
        let mut values = vec![
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            1e-5,
            1e16,
            0.1 + 0.2,
        ];
        let mut x = 0.7368_f64;
        for e in -300..300 {
            // A deterministic scatter of mantissas over every decade.
            x = (x * 3.987_654_321).fract() + 0.1;
            let v = x * 10f64.powi(e);
            values.extend([v, -v, f64::from_bits(v.to_bits() + 1)]);
        }
        let time: Vec<f64> = (0..values.len()).map(|i| i as f64 * 2.5e-5).collect();
        let text = channels_csv(&time, &[("v", &values)]).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time_s,v"));
        let mut n = 0;
        for ((line, t), v) in lines.zip(&time).zip(&values) {
            let (ta, va) = line.split_once(',').unwrap();
            assert_eq!(ta.parse::<f64>().unwrap().to_bits(), t.to_bits(), "{line}");
            assert_eq!(va.parse::<f64>().unwrap().to_bits(), v.to_bits(), "{line}");
            n += 1;
        }
        assert_eq!(n, values.len());
    }
}
