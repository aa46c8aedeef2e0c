//! The C interface on arbitrary input, called as C calls it: a parameter
//! file's text (either format, either model) through `whipple_bike_parse`,
//! or 26 raw doubles through `whipple_bike_from_parameters`, then every
//! analysis at numbers taken from the input (NaN, infinities, negative
//! speeds, short buffers included). No call may panic (a caught panic is
//! `WHIPPLE_BIKE_ERROR_INTERNAL`, and libFuzzer's hook aborts on the panic
//! itself), every status is one the header documents for that call, every
//! failure has a message, and a failed constructor leaves `*out` NULL.
//!
//! Input: byte 0 picks the format and flags, bytes 1–16 are two doubles x
//! and y, byte 17 a buffer capacity (its low six bits) and whether to run
//! the costly calls (its top two both set); the rest is the text, or, when
//! byte 0 says so, 26 doubles.

#![no_main]

use std::ffi::{c_char, c_int};
use std::ptr;

use libfuzzer_sys::fuzz_target;
use whipple_capi::*;

const HEADER: usize = 18;

fn message() -> String {
    let mut buffer = [0 as c_char; 64];
    let n = unsafe { whipple_bike_last_error(buffer.as_mut_ptr(), buffer.len()) };
    assert_eq!(buffer[n.min(63)], 0, "the message is NUL-terminated");
    let text = unsafe { std::ffi::CStr::from_ptr(buffer.as_ptr()) };
    text.to_string_lossy().into_owned()
}

/// `status` is one of `allowed`, and a failure has a message.
fn check(what: &str, status: c_int, allowed: &[c_int]) {
    assert!(
        allowed.contains(&status),
        "{what}: status {status} ({})",
        message()
    );
    if status != WHIPPLE_BIKE_OK {
        assert!(!message().is_empty(), "{what}: status {status} without a message");
    }
}

const OK: c_int = WHIPPLE_BIKE_OK;
const NONE: c_int = WHIPPLE_BIKE_NONE;
const ARGUMENT: c_int = WHIPPLE_BIKE_ERROR_ARGUMENT;
const PARAMETERS: c_int = WHIPPLE_BIKE_ERROR_PARAMETERS;
const BUFFER: c_int = WHIPPLE_BIKE_ERROR_BUFFER;
const UNSUPPORTED: c_int = WHIPPLE_BIKE_ERROR_UNSUPPORTED;
const NUMERICAL: c_int = WHIPPLE_BIKE_ERROR_NUMERICAL;

fuzz_target!(|data: &[u8]| {
    if data.len() < HEADER {
        return;
    }
    let (head, body) = data.split_at(HEADER);
    let x = f64::from_le_bytes(head[1..9].try_into().unwrap());
    let y = f64::from_le_bytes(head[9..17].try_into().unwrap());
    let capacity = usize::from(head[17] % 64);
    let flags = c_int::from(head[0] >> 2) % 3;
    let mut bike = ptr::null_mut();
    let mut text = [0 as c_char; 256];
    let status = if head[0] % 5 == 4 {
        if body.len() < 8 * 26 {
            return;
        }
        let values: Vec<f64> = body
            .chunks_exact(8)
            .take(26)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect();
        unsafe {
            whipple_bike_from_parameters(values.as_ptr(), flags, &mut bike, text.as_mut_ptr(), 256)
        }
    } else {
        let format = c_int::from(head[0] % 5);
        unsafe {
            whipple_bike_parse(
                body.as_ptr().cast(),
                body.len(),
                format,
                flags,
                &mut bike,
                text.as_mut_ptr(),
                256,
            )
        }
    };
    check("constructor", status, &[OK, ARGUMENT, PARAMETERS]);
    if status != OK {
        assert!(bike.is_null(), "a failed constructor left *out set");
        assert_ne!(text[0], 0, "a failed constructor left no message");
        return;
    }
    analyse(bike, x, y, capacity, head[17] >> 6 == 3, flags == 0);
    unsafe { whipple_bike_free(bike) };
});

fn analyse(bike: *mut whipple_bike, x: f64, y: f64, capacity: usize, costly: bool, strict: bool) {
    let (mut model, mut n, mut states) = (0, 0, 0);
    check("model", unsafe { whipple_bike_model(bike, &mut model, &mut n, &mut states) }, &[OK]);
    let whipple = model == WHIPPLE_BIKE_MODEL_WHIPPLE;
    let only_whipple = |status| if whipple { status } else { UNSUPPORTED };

    let speeds = [x, y, 5.0];
    let (mut re, mut im, mut modes) = ([0.0; 64], [0.0; 64], [0 as c_int; 64]);
    let status = unsafe {
        whipple_bike_eigenvalues(bike, speeds.as_ptr(), 3, re.as_mut_ptr(), im.as_mut_ptr(), capacity)
    };
    check("eigenvalues", status, &[OK, ARGUMENT, BUFFER, NUMERICAL]);
    let status = unsafe {
        whipple_bike_modes(
            bike,
            speeds.as_ptr(),
            3,
            re.as_mut_ptr(),
            im.as_mut_ptr(),
            modes.as_mut_ptr(),
            capacity,
        )
    };
    check("modes", status, &[OK, ARGUMENT, BUFFER, only_whipple(OK)]);

    let mut v = 0.0;
    for (what, f) in [
        ("weave", whipple_bike_weave_speed as unsafe extern "C" fn(_, _) -> _),
        ("capsize", whipple_bike_capsize_speed),
    ] {
        check(what, unsafe { f(bike, &mut v) }, &[OK, NONE, only_whipple(OK)]);
    }

    let mut count = 0;
    let mut ranges = [whipple_speed_range::default(); 64];
    let status =
        unsafe { whipple_bike_stable_speeds(bike, x, ranges.as_mut_ptr(), capacity, &mut count) };
    check("stable speeds", status, &[OK, ARGUMENT, BUFFER, NUMERICAL]);
    if status == OK {
        for r in &ranges[..count] {
            assert!(r.low < r.high && (r.bounded == 1) == r.high.is_finite(), "{r:?}");
        }
    }
    let mut crossings = [whipple_crossing::default(); 64];
    let status =
        unsafe { whipple_bike_crossings(bike, y, crossings.as_mut_ptr(), capacity, &mut count) };
    check("crossings", status, &[OK, ARGUMENT, BUFFER, NUMERICAL]);
    let mut roots = [whipple_double_root::default(); 64];
    let status = unsafe { whipple_bike_double_roots(bike, roots.as_mut_ptr(), capacity, &mut count) };
    check("double roots", status, &[OK, BUFFER, only_whipple(OK)]);
    let (mut w, mut c) = ([0.0; 26], [0.0; 26]);
    let status = unsafe { whipple_bike_speed_gradients(bike, w.as_mut_ptr(), c.as_mut_ptr()) };
    check("gradients", status, &[OK, NUMERICAL, only_whipple(OK)]);
    let mut pitch = 0.0;
    let status = unsafe { whipple_bike_pitch(bike, x, y, &mut pitch) };
    check("pitch", status, &[OK, ARGUMENT, NUMERICAL]);

    // The costly ones (a turn at a lean from y, a short simulation from
    // upright at speed x), for one input in four: the capacity byte's top
    // bits say which. Their work is bounded by the library, a simulation by
    // the integrator's 100 000 steps; that is about 3 s on a bicycle
    // accepted with warnings whose rates are huge, so the simulation runs
    // on bicycles that pass the rules strictly (and this target with
    // `-timeout=10`).
    if !costly {
        return;
    }
    let mut turn = whipple_steady_turn::default();
    let status = unsafe { whipple_bike_steady_turn(bike, x, y, &mut turn) };
    check("steady turn", status, &[OK, ARGUMENT, NUMERICAL, only_whipple(OK)]);
    let mut start = [0.0; 13];
    let status = unsafe { whipple_bike_upright(bike, x, start.as_mut_ptr(), states) };
    check("upright", status, &[OK, ARGUMENT]);
    if !strict {
        return;
    }
    let duration = if y.is_finite() { y.abs().min(0.02) } else { y };
    let mut samples = [0.0; 17 * 8];
    let (mut rows, mut ending) = (0, 0);
    let torques = [1.0, -1.0, 0.0, 0.5];
    let status = unsafe {
        whipple_bike_simulate(
            bike,
            start.as_ptr(),
            states,
            torques.as_ptr(),
            n + 1,
            duration,
            0.01,
            samples.as_mut_ptr(),
            samples.len(),
            &mut rows,
            &mut ending,
        )
    };
    check("simulate", status, &[OK, ARGUMENT, BUFFER, NUMERICAL]);
}
