//! The batch paths (issue #16) compute exactly what one bicycle at a time
//! does: the vectorized closed forms bit for bit, the batched stable-range
//! study range for range.

use whipple::Bicycle;
use whipple_generated::lanes::{LANES, Lanes};
use whipple_generated::{ParameterLanes, Parameters, closed_forms};
use whipple_tests::{RandomBicycles, Space, batch_bicycles};

fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

#[test]
fn vectorized_closed_forms_are_the_scalar_ones_bit_for_bit() {
    let p = batch_bicycles();
    let canonical = closed_forms::canonical_many(&p);
    let characteristic = closed_forms::characteristic_many(&p);
    assert_eq!((canonical.len(), characteristic.len()), (p.len(), p.len()));
    for (k, b) in p.iter().enumerate() {
        let one = closed_forms::canonical(b);
        for (x, y) in one.iter().flatten().zip(canonical[k].iter().flatten()) {
            assert!(same(*x, *y), "canonical of bicycle {k}: {x} vs {y}");
        }
        let one = closed_forms::characteristic(b);
        for (x, y) in one.iter().flatten().zip(characteristic[k].iter().flatten()) {
            assert!(same(*x, *y), "characteristic of bicycle {k}: {x} vs {y}");
        }
    }
    // The chunk layout directly.
    let chunks = ParameterLanes::chunks(&p);
    assert_eq!(chunks.len(), p.len().div_ceil(LANES));
    let mut out = vec![[[Lanes::splat(1.0); 4]; 4]; 3];
    closed_forms::canonical_chunks_into(&chunks, &mut out);
    assert_eq!(out.len(), chunks.len());
    for (c, k) in out.iter().enumerate() {
        for i in 0..LANES {
            let b = &p[(c * LANES + i).min(p.len() - 1)];
            let one = closed_forms::canonical(b);
            for m in 0..4 {
                for e in 0..4 {
                    assert!(same(one[m][e], k[m][e].0[i]), "chunk {c} lane {i}");
                }
            }
        }
    }
    assert!(closed_forms::canonical_many(&[]).is_empty());
}

#[test]
fn gathering_pads_with_the_last_bicycle() {
    let p: Vec<Parameters> = RandomBicycles::new(Space::Typical, 3).take(3).collect();
    let l = ParameterLanes::gather(&p);
    for i in 0..LANES {
        assert_eq!(l.lane(i), p[i.min(2)]);
    }
    assert!(ParameterLanes::gather(&[]).lane(0).w.is_nan());
}

#[test]
fn the_batched_study_is_the_one_bicycle_study() {
    let p: Vec<Parameters> = RandomBicycles::new(Space::Typical, 21)
        .take(2001)
        .chain(RandomBicycles::new(Space::Extreme, 22).take(999))
        .collect();
    for v_max in [10.0, f64::INFINITY] {
        let many = whipple::stable_speeds_many(&p, v_max);
        assert_eq!(many.len(), p.len());
        let mut stable = 0;
        for (b, ranges) in p.iter().zip(&many) {
            assert_eq!(&Bicycle::from(*b).stable_speeds(v_max), ranges);
            stable += usize::from(!ranges.is_empty());
        }
        // Not a vacuous comparison: most typical bicycles are self-stable somewhere.
        assert!(stable > 1000, "{stable}");
    }
}
