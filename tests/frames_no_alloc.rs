//! The interpolated Earth orientation and the Sun/Moon cache do not allocate after
//! construction — including when they compute new knots — so the step thread can call them.

mod common;

use adcs_hil::env::ephemeris::Ephemeris;
use adcs_hil::frames::{EarthOrientation, EarthRotationModel};
use adcs_hil::time::{Duration, Eop, Epoch};
use common::alloc::allocations;
use nalgebra::Vector3;

#[global_allocator]
static GLOBAL: common::alloc::Counting = common::alloc::Counting;

#[test]
fn no_allocation_in_the_hot_calls() {
    let mut eo = EarthOrientation::new(Eop::vendored(), EarthRotationModel::Iau2006Cio);
    let mut eph = Ephemeris::new();
    let e0 = Epoch::from_gregorian_utc_at_midnight(2018, 1, 22);
    let r = Vector3::new(7e6, 0.0, 0.0);
    let v = Vector3::new(0.0, 7.5e3, 0.0);
    // Warm-up call (the vendored table is parsed once per process, on first use).
    let _ = eo.frame(e0);
    let _ = eph.sun_moon_gcrf_m(e0);
    let mut acc = 0.0;
    // Six hours at 10 s: crosses several knots of both caches.
    let n = allocations(|| {
        for i in 0..2160 {
            let e = e0 + Duration::from_seconds(i as f64 * 10.0);
            let f = eo.frame(e);
            let (ri, vi) = f.pv_itrf_from_gcrf(&r, &v);
            let (s, m) = eph.sun_moon_gcrf_m(e);
            acc += ri.x + vi.y + s.z + m.x + eo.r_itrf_gcrf(e)[(0, 0)];
        }
    });
    assert!(acc.is_finite());
    // The counter works: one allocation is seen.
    assert_eq!(allocations(|| drop(std::hint::black_box(vec![1u8; 16]))), 1);
    assert_eq!(n, 0, "allocations in the hot calls");
}
