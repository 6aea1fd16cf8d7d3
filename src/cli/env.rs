//! `adcs-hil env igrf|msis|sun|moon --csv IN [--out OUT]`: evaluate one environment model on a
//! CSV of inputs and write a CSV of outputs (to check our numbers against NOAA's calculators,
//! or against reference software).
//!
//! Input: a header line naming the columns (any order, extra columns ignored), then one row per
//! point; empty lines and lines starting with `#` are skipped; fields are plain (no quoting).
//! `utc` is ISO 8601 (`2018-01-22T00:00:00Z`). A malformed row is an error naming its line;
//! a UTF-8 byte-order mark before the header is skipped; a column named twice is refused.
//!
//! | model | reads | writes (after the inputs) |
//! |---|---|---|
//! | `igrf` | `utc,lat_deg,lon_deg,alt_km` (geodetic, WGS84) | `b_north_nt,b_east_nt,b_down_nt,b_total_nt` (geodetic NED), `decimal_year` |
//! | `msis` | `utc,lat_deg,lon_deg,alt_km,f107,f107a,ap` [+ `ap_array`] | `doy,ut_s,lst_h,rho_kgm3,t_k,t_exo_k` |
//! | `sun`, `moon` | `utc` | `x_m,y_m,z_m` (geocentric, geometric, GCRF) |
//!
//! * IGRF-14 (`env::magnetic`), degree `--degree` (13), official decimal-year time convention,
//!   geodetic NED on the WGS84 ellipsoid (`--ellipsoid igrf-fortran`: the official program's
//!   rounded a², b², to reproduce it bit for bit).
//! * NRLMSISE-00 `gtd7d` (total mass density including anomalous oxygen; temperature at
//!   altitude): `f107` of the previous day, `f107a` the 81-day mean, `ap` the daily Ap (switch
//!   9 = 1); day of year and UT seconds of the UTC epoch; local solar time UT/3600 + lon/15, as
//!   the model's documentation recommends (not wrapped). An optional `ap_array` column (7 values
//!   separated by `;`: daily Ap, 3-h ap now, −3 h, −6 h, −9 h, means of −12…−33 h and −36…−57 h)
//!   selects the storm-time mode (switch 9 = −1). 0 ≤ alt_km ≤ 1000.
//! * Sun and Moon: the analytic series of `env::ephemeris` (SOFA epv00 / moon98) through the
//!   simulator's own interpolating cache (`Ephemeris`, hourly knots: ≤ 1 cm for the Sun,
//!   ~8 cm for the Moon, far below the series' km-level error), so the output is what the
//!   integrator sees; `--direct` evaluates the series at every row (profiled: 96 % of a
//!   direct Sun run is `epv00`'s ~2000 terms, each a sin and a cos; parsing the epoch < 1 %).
//!
//! The input is read one row at a time (memory does not grow with it); `--out` is written to
//! a temporary file renamed over it when the run succeeds (see `output`).

use super::output::CsvOut;
use super::signal;
use adcs_hil::env::atmosphere::{gtd7d, mean_local_solar_time_h, MsisInput, Switches};
use adcs_hil::env::domain;
use adcs_hil::env::ephemeris::{moon_gcrf_m, sun_gcrf_m, Ephemeris};
use adcs_hil::env::magnetic::{decimal_year, Ellipsoid, Igrf};
use adcs_hil::env::space_weather::utc_day_doy_seconds;
use adcs_hil::record::{shown, Escaped};
use anyhow::{anyhow, bail, Context, Result};
use hifitime::Epoch;
use std::fs::File;
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::str::FromStr;

const IGRF_HEADER: &str =
    "utc,lat_deg,lon_deg,alt_km,b_north_nt,b_east_nt,b_down_nt,b_total_nt,decimal_year";
const MSIS_HEADER: &str =
    "utc,lat_deg,lon_deg,alt_km,f107,f107a,ap,doy,ut_s,lst_h,rho_kgm3,t_k,t_exo_k";
const BODY_HEADER: &str = "utc,x_m,y_m,z_m";

const IGRF_COLUMNS: &str =
    "Columns: reads utc,lat_deg,lon_deg,alt_km (geodetic, WGS84); writes them, then \
b_north_nt,b_east_nt,b_down_nt,b_total_nt (geodetic NED) and decimal_year.";
const MSIS_COLUMNS: &str = "Columns: reads utc,lat_deg,lon_deg,alt_km,f107,f107a,ap (f107 of the previous day, \
f107a the 81-day mean, ap the daily Ap; 0 <= alt_km <= 1000) and optionally ap_array (7 values separated by `;`: \
the storm-time mode); writes them, then doy,ut_s,lst_h,rho_kgm3,t_k,t_exo_k.";
const BODY_COLUMNS: &str =
    "Columns: reads utc; writes utc,x_m,y_m,z_m (geocentric, geometric, GCRF).";
const COLUMNS: &str = "Input CSV: a header naming the columns (any order, extra ones ignored), one row per \
point; empty lines and `#` lines are skipped; utc is ISO 8601 (2018-01-22T00:00:00Z).
  igrf       reads utc,lat_deg,lon_deg,alt_km; writes them + b_north_nt,b_east_nt,b_down_nt,b_total_nt,decimal_year
  msis       reads utc,lat_deg,lon_deg,alt_km,f107,f107a,ap [+ ap_array]; writes them + doy,ut_s,lst_h,rho_kgm3,t_k,t_exo_k
  sun, moon  reads utc; writes utc,x_m,y_m,z_m (GCRF)
--out is written whole or not at all (an existing file is kept when the run fails) and may not be the input.

Examples:
  adcs-hil env igrf --csv points.csv --out b.csv
  adcs-hil env msis --csv points.csv --out rho.csv
  adcs-hil env sun --csv times.csv --out sun.csv";

#[derive(Debug, clap::Args)]
#[command(after_help = COLUMNS)]
pub struct Args {
    #[command(subcommand)]
    pub model: Model,
}

#[derive(Debug, clap::Subcommand)]
pub enum Model {
    /// IGRF-14 geomagnetic field: geodetic NED (nT).
    #[command(after_help = IGRF_COLUMNS)]
    Igrf(IgrfArgs),
    /// NRLMSISE-00 total mass density and temperature.
    #[command(after_help = MSIS_COLUMNS)]
    Msis(Io),
    /// Geocentric Sun position, GCRF (m).
    #[command(after_help = BODY_COLUMNS)]
    Sun(BodyArgs),
    /// Geocentric Moon position, GCRF (m).
    #[command(after_help = BODY_COLUMNS)]
    Moon(BodyArgs),
}

#[derive(Debug, clap::Args)]
pub struct BodyArgs {
    #[command(flatten)]
    pub io: Io,
    /// Evaluate the series at every row instead of interpolating the simulator's hourly
    /// knots (which differ from it by ≤ 1 cm for the Sun, ~8 cm for the Moon). For rows in
    /// time order the knots are ~40× faster for the Sun; for rows hours apart in random order
    /// each row needs four knots, and `--direct` is faster.
    #[arg(long)]
    pub direct: bool,
}

#[derive(Debug, clap::Args)]
pub struct Io {
    /// Input CSV.
    #[arg(long)]
    pub csv: PathBuf,
    /// Output CSV (default: standard output).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum EllipsoidArg {
    /// WGS84 (a = 6378137 m, 1/f = 298.257223563).
    Wgs84,
    /// The rounded a², b² of the official IGRF Fortran program.
    IgrfFortran,
}

#[derive(Debug, clap::Args)]
pub struct IgrfArgs {
    #[command(flatten)]
    pub io: Io,
    /// Synthesis degree, 1..=13.
    #[arg(long, default_value_t = 13)]
    pub degree: usize,
    /// Ellipsoid of the geodetic coordinates.
    #[arg(long, value_enum, default_value_t = EllipsoidArg::Wgs84)]
    pub ellipsoid: EllipsoidArg,
    /// A `.shc` coefficient file instead of the embedded IGRF-14.
    #[arg(long)]
    pub coefficients: Option<PathBuf>,
}

/// The input CSV, read one row at a time (the file is never held whole).
struct Input {
    file: String,
    header: Vec<String>,
    src: BufReader<File>,
    line: String,
    /// 1-based number of the line in `line`.
    n: usize,
    /// Byte ranges of the (trimmed) fields of `line`.
    spans: Vec<(usize, usize)>,
}

impl Input {
    /// Opens `path` and reads its header (a UTF-8 byte-order mark is skipped; a column named
    /// twice is refused).
    fn open(path: &Path) -> Result<Input> {
        let file = shown(path);
        let src = File::open(path).with_context(|| format!("cannot read {file}"))?;
        let mut t = Input {
            file,
            header: Vec::new(),
            src: BufReader::new(src),
            line: String::new(),
            n: 0,
            spans: Vec::new(),
        };
        if !t.next_line()? {
            bail!("{}: no header line", t.file);
        }
        t.header = (0..t.spans.len()).map(|i| t.get(i).to_string()).collect();
        for (j, c) in t.header.iter().enumerate() {
            if let Some(i) = t.header[..j].iter().position(|h| h == c) {
                bail!(
                    "{}:{}: column `{}` is named twice (fields {} and {})",
                    t.file,
                    t.n,
                    Escaped(c),
                    i + 1,
                    j + 1
                );
            }
        }
        Ok(t)
    }

    /// Reads the next line that is not empty or a comment into `line` and `spans`.
    fn next_line(&mut self) -> Result<bool> {
        loop {
            self.line.clear();
            let got = self
                .src
                .read_line(&mut self.line)
                .map_err(|e| anyhow!("{}:{}: cannot read the line: {e}", self.file, self.n + 1))?;
            if got == 0 {
                return Ok(false);
            }
            self.n += 1;
            if self.n == 1 {
                if let Some(rest) = self.line.strip_prefix('\u{feff}') {
                    self.line = rest.to_string();
                }
            }
            let end = self.line.trim_end().len();
            self.line.truncate(end);
            let start = self.line.len() - self.line.trim_start().len();
            self.line.drain(..start);
            if self.line.is_empty() || self.line.starts_with('#') {
                continue;
            }
            self.spans.clear();
            let mut pos = 0;
            for f in self.line.split(',') {
                let e = pos + f.trim_end().len();
                let s = (pos + f.len() - f.trim_start().len()).min(e);
                self.spans.push((s, e));
                pos += f.len() + 1;
            }
            return Ok(true);
        }
    }

    /// Advances to the next data row (`false` at the end); a row must have the header's
    /// field count.
    fn next_row(&mut self) -> Result<bool> {
        if !self.next_line()? {
            return Ok(false);
        }
        if self.spans.len() != self.header.len() {
            bail!(
                "{}:{}: expected {} fields (as the header), found {}",
                self.file,
                self.n,
                self.header.len(),
                self.spans.len()
            );
        }
        Ok(true)
    }

    /// Field `col` of the current line.
    fn get(&self, col: usize) -> &str {
        let (s, e) = self.spans[col];
        &self.line[s..e]
    }

    /// Index of a required column.
    fn col(&self, name: &str) -> Result<usize> {
        self.opt_col(name).ok_or_else(|| {
            anyhow!(
                "{}: the header has no column `{name}` (it has: {})",
                self.file,
                Escaped(&self.header.join(","))
            )
        })
    }

    fn opt_col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    fn num(&self, col: usize) -> Result<f64> {
        let s = self.get(col);
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => bail!(
                "{}:{}: column `{}`: `{}` is not a finite number",
                self.file,
                self.n,
                Escaped(&self.header[col]),
                Escaped(s)
            ),
        }
    }

    fn epoch(&self, col: usize) -> Result<Epoch> {
        let s = self.get(col);
        Epoch::from_str(s).map_err(|e| {
            anyhow!(
                "{}:{}: column `utc`: `{}` is not an ISO 8601 UTC epoch: {e}",
                self.file,
                self.n,
                Escaped(s)
            )
        })
    }

    /// An error if a stop signal arrived (checked before each row).
    fn stop(&self, out: &CsvOut) -> Result<()> {
        match signal::pending() {
            None => Ok(()),
            Some(sig) => bail!(
                "stopped by {} before {}:{}; {}",
                signal::name(sig),
                self.file,
                self.n,
                out.left()
            ),
        }
    }
}

pub fn run(a: Args) -> Result<()> {
    signal::install();
    match a.model {
        Model::Igrf(g) => igrf(g),
        Model::Msis(io) => msis(io),
        Model::Sun(b) => body(b, true),
        Model::Moon(b) => body(b, false),
    }
}

fn igrf(a: IgrfArgs) -> Result<()> {
    let model = match &a.coefficients {
        Some(p) => Igrf::from_shc_file(p)?,
        None => Igrf::igrf14(),
    }
    .with_degree(a.degree)
    .map_err(|e| anyhow!("--degree: {e}"))?;
    let ell = match a.ellipsoid {
        EllipsoidArg::Wgs84 => Ellipsoid::WGS84,
        EllipsoidArg::IgrfFortran => Ellipsoid::IGRF_FORTRAN,
    };
    let mut t = Input::open(&a.io.csv)?;
    let c = [
        t.col("utc")?,
        t.col("lat_deg")?,
        t.col("lon_deg")?,
        t.col("alt_km")?,
    ];
    let mut inputs = vec![a.io.csv.as_path()];
    inputs.extend(a.coefficients.as_deref());
    let mut w = CsvOut::create(a.io.out.as_deref(), &inputs, IGRF_HEADER)?;
    let mut warned = false;
    while t.next_row()? {
        t.stop(&w)?;
        let epoch = t.epoch(c[0])?;
        let (lat, lon, alt) = (t.num(c[1])?, t.num(c[2])?, t.num(c[3])?);
        let n = t.n;
        // The models' input domain (env::domain): one rule for IGRF and NRLMSISE-00.
        domain::check_lat_lon_deg(lat, lon).map_err(|e| anyhow!("{}:{n}: {e}", t.file))?;
        domain::check_igrf_alt_km(lat, alt).map_err(|e| anyhow!("{}:{n}: {e}", t.file))?;
        let dy = decimal_year(epoch);
        match domain::check_igrf_year(dy, model.epoch_range()) {
            Ok(None) => {}
            Ok(Some(w)) => {
                if !warned {
                    tracing::warn!("{}:{n}: {w}", t.file);
                    warned = true;
                }
            }
            Err(e) => bail!("{}:{n}: column `utc`: {e}", t.file),
        }
        let b =
            model.b_ned_geodetic_t(dy, lat.to_radians(), lon.to_radians(), alt * 1e3, &ell) * 1e9;
        let utc = t.get(c[0]);
        w.row(|w| {
            write!(
                w,
                "{utc},{lat},{lon},{alt},{},{},{},{},{dy}",
                b.x,
                b.y,
                b.z,
                b.norm()
            )
        })?;
    }
    w.commit()?;
    Ok(())
}

fn msis(io: Io) -> Result<()> {
    let mut t = Input::open(&io.csv)?;
    let c = [
        t.col("utc")?,
        t.col("lat_deg")?,
        t.col("lon_deg")?,
        t.col("alt_km")?,
        t.col("f107")?,
        t.col("f107a")?,
        t.col("ap")?,
    ];
    let ap_array = t.opt_col("ap_array");
    let mut w = CsvOut::create(io.out.as_deref(), &[io.csv.as_path()], MSIS_HEADER)?;
    while t.next_row()? {
        t.stop(&w)?;
        let epoch = t.epoch(c[0])?;
        let mut v = [0.0; 6];
        for (k, x) in v.iter_mut().enumerate() {
            *x = t.num(c[k + 1])?;
        }
        let [lat, lon, alt, f107, f107a, ap_daily] = v;
        let (file, n) = (&t.file, t.n);
        domain::check_lat_lon_deg(lat, lon).map_err(|e| anyhow!("{file}:{n}: {e}"))?;
        let (mut ap, mut switches) = ([ap_daily; 7], Switches::all_on());
        if let Some(k) = ap_array {
            let cell = t.get(k);
            let count = cell.split(';').count();
            if count != 7 {
                bail!(
                    "{file}:{n}: column `ap_array`: expected 7 values separated by `;`, found {count}"
                );
            }
            for (slot, p) in ap.iter_mut().zip(cell.split(';').map(str::trim)) {
                *slot = p
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        anyhow!(
                            "{file}:{n}: column `ap_array`: `{}` is not a number",
                            Escaped(p)
                        )
                    })?;
            }
            switches = Switches::storm();
        }
        let (_, doy, ut_s) = utc_day_doy_seconds(epoch);
        let input = MsisInput {
            doy,
            ut_s,
            alt_km: alt,
            lat_deg: lat,
            lon_deg: lon,
            lst_h: mean_local_solar_time_h(ut_s, lon),
            f107a_sfu: f107a,
            f107_sfu: f107,
            ap,
        };
        let o = gtd7d(&input, &switches).map_err(|e| anyhow!("{file}:{n}: {e}"))?;
        let utc = t.get(c[0]);
        w.row(|w| {
            write!(
                w,
                "{utc},{lat},{lon},{alt},{f107},{f107a},{ap_daily},{doy},{ut_s},{},{},{},{}",
                input.lst_h, o.rho_kgm3, o.t_alt_k, o.t_exo_k
            )
        })?;
    }
    w.commit()?;
    Ok(())
}

fn body(a: BodyArgs, sun: bool) -> Result<()> {
    let io = a.io;
    let mut t = Input::open(&io.csv)?;
    let c = t.col("utc")?;
    let mut w = CsvOut::create(io.out.as_deref(), &[io.csv.as_path()], BODY_HEADER)?;
    let mut eph = Ephemeris::new();
    while t.next_row()? {
        t.stop(&w)?;
        let e = t.epoch(c)?;
        let p = match (a.direct, sun) {
            (true, true) => sun_gcrf_m(e),
            (true, false) => moon_gcrf_m(e),
            (false, true) => eph.sun_gcrf_m(e),
            (false, false) => eph.moon_gcrf_m(e),
        };
        let utc = t.get(c);
        w.row(|w| write!(w, "{utc},{},{},{}", p.x, p.y, p.z))?;
    }
    w.commit()?;
    Ok(())
}
