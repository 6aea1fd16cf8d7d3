//! `adcs-hil env igrf|msis|sun|moon --csv IN [--out OUT]`: evaluate one environment model on a
//! CSV of inputs and write a CSV of outputs (to check our numbers against NOAA's calculators,
//! or against reference software).
//!
//! Input: a header line naming the columns (any order, extra columns ignored), then one row per
//! point; empty lines and lines starting with `#` are skipped; fields are plain (no quoting).
//! `utc` is ISO 8601 (`2018-01-22T00:00:00Z`). A malformed row is an error naming its line.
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
//! * Sun and Moon: the analytic series of `env::ephemeris` (SOFA epv00 / moon98), evaluated
//!   directly (no cache).

use adcs_hil::env::atmosphere::{gtd7d, mean_local_solar_time_h, MsisInput, Switches};
use adcs_hil::env::domain;
use adcs_hil::env::ephemeris::{moon_gcrf_m, sun_gcrf_m};
use adcs_hil::env::magnetic::{decimal_year, Ellipsoid, Igrf};
use adcs_hil::env::space_weather::utc_day_doy_seconds;
use anyhow::{anyhow, bail, Context, Result};
use hifitime::Epoch;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::str::FromStr;

#[derive(Debug, clap::Args)]
pub struct Args {
    #[command(subcommand)]
    pub model: Model,
}

#[derive(Debug, clap::Subcommand)]
pub enum Model {
    /// IGRF-14 geomagnetic field: geodetic NED (nT).
    Igrf(IgrfArgs),
    /// NRLMSISE-00 total mass density and temperature.
    Msis(Io),
    /// Geocentric Sun position, GCRF (m).
    Sun(Io),
    /// Geocentric Moon position, GCRF (m).
    Moon(Io),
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

/// The input table: header columns and the data rows with their 1-based line numbers.
struct Table {
    file: String,
    header: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
}

impl Table {
    fn read(path: &Path) -> Result<Table> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {file}"))?;
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let (_, head) = lines
            .next()
            .ok_or_else(|| anyhow!("{file}: no header line"))?;
        let header: Vec<String> = head.split(',').map(|s| s.trim().to_string()).collect();
        let mut rows = Vec::new();
        for (n, l) in lines {
            let f: Vec<String> = l.split(',').map(|s| s.trim().to_string()).collect();
            if f.len() != header.len() {
                bail!(
                    "{file}:{n}: expected {} fields (as the header), found {}",
                    header.len(),
                    f.len()
                );
            }
            rows.push((n, f));
        }
        Ok(Table { file, header, rows })
    }

    /// Index of a required column.
    fn col(&self, name: &str) -> Result<usize> {
        self.header.iter().position(|h| h == name).ok_or_else(|| {
            anyhow!(
                "{}: the header has no column `{name}` (it has: {})",
                self.file,
                self.header.join(",")
            )
        })
    }

    fn opt_col(&self, name: &str) -> Option<usize> {
        self.header.iter().position(|h| h == name)
    }

    fn num(&self, line: usize, row: &[String], col: usize) -> Result<f64> {
        let s = &row[col];
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => bail!(
                "{}:{line}: column `{}`: `{s}` is not a finite number",
                self.file,
                self.header[col]
            ),
        }
    }

    fn epoch(&self, line: usize, row: &[String], col: usize) -> Result<Epoch> {
        let s = &row[col];
        Epoch::from_str(s).map_err(|e| {
            anyhow!(
                "{}:{line}: column `utc`: `{s}` is not an ISO 8601 UTC epoch: {e}",
                self.file
            )
        })
    }
}

fn sink(out: &Option<PathBuf>) -> Result<std::io::BufWriter<Box<dyn Write>>> {
    let w: Box<dyn Write> = match out {
        Some(p) => Box::new(
            std::fs::File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
        ),
        None => Box::new(std::io::stdout().lock()),
    };
    Ok(std::io::BufWriter::new(w))
}

pub fn run(a: Args) -> Result<()> {
    match a.model {
        Model::Igrf(g) => igrf(g),
        Model::Msis(io) => msis(io),
        Model::Sun(io) => body(io, sun_gcrf_m),
        Model::Moon(io) => body(io, moon_gcrf_m),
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
    let t = Table::read(&a.io.csv)?;
    let c = [
        t.col("utc")?,
        t.col("lat_deg")?,
        t.col("lon_deg")?,
        t.col("alt_km")?,
    ];
    let mut w = sink(&a.io.out)?;
    writeln!(
        w,
        "utc,lat_deg,lon_deg,alt_km,b_north_nt,b_east_nt,b_down_nt,b_total_nt,decimal_year"
    )?;
    let mut warned = false;
    for (n, row) in &t.rows {
        let epoch = t.epoch(*n, row, c[0])?;
        let (lat, lon, alt) = (
            t.num(*n, row, c[1])?,
            t.num(*n, row, c[2])?,
            t.num(*n, row, c[3])?,
        );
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
        writeln!(
            w,
            "{},{lat},{lon},{alt},{},{},{},{},{dy}",
            row[c[0]],
            b.x,
            b.y,
            b.z,
            b.norm()
        )?;
    }
    w.flush()?;
    Ok(())
}

fn msis(io: Io) -> Result<()> {
    let t = Table::read(&io.csv)?;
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
    let mut w = sink(&io.out)?;
    writeln!(
        w,
        "utc,lat_deg,lon_deg,alt_km,f107,f107a,ap,doy,ut_s,lst_h,rho_kgm3,t_k,t_exo_k"
    )?;
    for (n, row) in &t.rows {
        let epoch = t.epoch(*n, row, c[0])?;
        let v: Vec<f64> = (1..7)
            .map(|k| t.num(*n, row, c[k]))
            .collect::<Result<_>>()?;
        let (lat, lon, alt, f107, f107a, ap_daily) = (v[0], v[1], v[2], v[3], v[4], v[5]);
        domain::check_lat_lon_deg(lat, lon).map_err(|e| anyhow!("{}:{n}: {e}", t.file))?;
        let (mut ap, mut switches) = ([ap_daily; 7], Switches::all_on());
        if let Some(k) = ap_array {
            let parts: Vec<&str> = row[k].split(';').map(str::trim).collect();
            if parts.len() != 7 {
                bail!(
                    "{}:{n}: column `ap_array`: expected 7 values separated by `;`, found {}",
                    t.file,
                    parts.len()
                );
            }
            for (slot, p) in ap.iter_mut().zip(&parts) {
                *slot = p
                    .parse::<f64>()
                    .ok()
                    .filter(|x| x.is_finite())
                    .ok_or_else(|| {
                        anyhow!("{}:{n}: column `ap_array`: `{p}` is not a number", t.file)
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
        let o = gtd7d(&input, &switches).map_err(|e| anyhow!("{}:{n}: {e}", t.file))?;
        writeln!(
            w,
            "{},{lat},{lon},{alt},{f107},{f107a},{ap_daily},{doy},{ut_s},{},{},{},{}",
            row[c[0]], input.lst_h, o.rho_kgm3, o.t_alt_k, o.t_exo_k
        )?;
    }
    w.flush()?;
    Ok(())
}

fn body(io: Io, position: fn(Epoch) -> nalgebra::Vector3<f64>) -> Result<()> {
    let t = Table::read(&io.csv)?;
    let c = t.col("utc")?;
    let mut w = sink(&io.out)?;
    writeln!(w, "utc,x_m,y_m,z_m")?;
    for (n, row) in &t.rows {
        let p = position(t.epoch(*n, row, c)?);
        writeln!(w, "{},{},{},{}", row[c], p.x, p.y, p.z)?;
    }
    w.flush()?;
    Ok(())
}
