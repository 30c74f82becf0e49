//! `fmi2DeSerializeFMUstate` is total: any bytes give `fmi2Error` with a message, or exactly a
//! state the FMU serialized. Real states of every FMU are mutated (bit flips, byte overwrites,
//! truncation, extension, crafted lengths) with and without a recomputed digest; the instance
//! must refuse them, or continue from them without crashing, hanging or reporting a non-finite
//! number.

mod common;

use common::{outputs, Fmu, Instance, ERROR, OK};
use fmi_export::ModelInfo;
use proptest::prelude::*;
use sha2::{Digest, Sha256};
use std::sync::OnceLock;

const HEADER_SUFFIX: usize = b" FMU state v4\n".len();
const DIGEST: usize = 32;

/// Each FMU loaded once, with a state serialized after a few steps from the defaults.
struct Subject {
    fmu: Fmu,
    info: &'static ModelInfo,
    bytes: Vec<u8>,
}

fn subjects() -> &'static [Subject] {
    static SUBJECTS: OnceLock<Vec<Subject>> = OnceLock::new();
    SUBJECTS.get_or_init(|| load_subjects(Fmu::load))
}

/// The release builds: nalgebra's size check wraps around there (a debug build panics).
fn release_subjects() -> &'static [Subject] {
    static SUBJECTS: OnceLock<Vec<Subject>> = OnceLock::new();
    SUBJECTS.get_or_init(|| load_subjects(Fmu::load_release))
}

fn load_subjects(load: fn(&str, &str) -> Fmu) -> Vec<Subject> {
    fmus::all()
        .into_iter()
        .map(|f| {
            let fmu = load(f.package, f.info.guid);
            let bytes = {
                let i = fmu.instantiate("source");
                i.initialize();
                for k in 0..3 {
                    assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), OK, "{}", i.log.last());
                }
                let s = i.get_state();
                i.serialize(s)
            };
            Subject {
                fmu,
                info: f.info,
                bytes,
            }
        })
        .collect()
}

fn payload_start(s: &Subject) -> usize {
    HEADER_SUFFIX + s.info.name.len() + s.info.guid.len() + DIGEST
}

/// The bytes with the digest made to match the (changed) payload again: what a deliberate
/// forger would send, so only the validation of the decoded state stands in the way.
fn resealed(s: &Subject, mut bytes: Vec<u8>) -> Vec<u8> {
    let at = HEADER_SUFFIX + s.info.name.len() + s.info.guid.len();
    if bytes.len() >= at + DIGEST {
        let sum = Sha256::digest(&bytes[at + DIGEST..]);
        bytes[at..at + DIGEST].copy_from_slice(&sum);
    }
    bytes
}

/// Deserializes `bytes` into a fresh instance. A refusal must be `fmi2Error` with a message;
/// an accepted state must be the original bytes, or (resealed) one the instance can set, read
/// and step from with finite outputs or a clean error.
fn offer(s: &Subject, bytes: &[u8], resealed: bool) {
    let i = s.fmu.instantiate("target");
    match i.deserialize(bytes) {
        Err(status) => {
            assert_eq!(status, ERROR);
            assert!(
                i.log.last().contains("FMU state"),
                "refusal without a reason: {}",
                i.log.last()
            );
        }
        Ok(state) => {
            assert!(resealed || bytes == s.bytes, "corrupt bytes were accepted");
            continue_from(&i, state, s.info);
        }
    }
}

fn continue_from(i: &Instance, state: fmi_sys::fmi2::fmi2FMUstate, info: &ModelInfo) {
    assert_eq!(i.set_state(state), OK, "{}", i.log.last());
    let mut t = f64::NAN;
    let status = unsafe {
        i.fmu.lib.fmi2GetRealStatus(
            i.c,
            fmi_sys::fmi2::fmi2StatusKind_fmi2LastSuccessfulTime,
            &mut t,
        )
    };
    if status != OK {
        return; // not in a state that steps
    }
    if i.do_step(t, 1e-3) == OK {
        for (vr, v) in outputs(info).iter().zip(i.get_reals(&outputs(info))) {
            assert!(v.is_finite(), "output {vr} = {v} after a step");
        }
    }
}

#[derive(Clone, Debug)]
enum Mutation {
    FlipBit(usize, u8),
    Overwrite(usize, u8),
    Truncate(usize),
    Extend(Vec<u8>),
    /// A varint-sized length or dimension raised: 5 bytes of 0xff... spliced in at the index.
    Splice(usize, Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        (any::<usize>(), 0..8u8).prop_map(|(i, b)| Mutation::FlipBit(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Mutation::Overwrite(i, b)),
        any::<usize>().prop_map(Mutation::Truncate),
        prop::collection::vec(any::<u8>(), 1..16).prop_map(Mutation::Extend),
        (
            any::<usize>(),
            prop_oneof![
                Just(vec![0x80, 0x80, 0x80, 0x80, 0x10]),
                Just(vec![0xff, 0xff, 0xff, 0xff, 0x0f]),
                Just(vec![0xff; 10]),
                Just(vec![0x00]),
            ]
        )
            .prop_map(|(i, b)| Mutation::Splice(i, b)),
    ]
}

/// Mutates the payload (after the digest) of `bytes`.
fn apply(m: &Mutation, bytes: &[u8], start: usize) -> Vec<u8> {
    let mut b = bytes.to_vec();
    let n = b.len() - start;
    match m {
        Mutation::FlipBit(i, bit) => b[start + i % n] ^= 1 << bit,
        Mutation::Overwrite(i, v) => b[start + i % n] = *v,
        Mutation::Truncate(i) => b.truncate(start + i % n),
        Mutation::Extend(tail) => b.extend_from_slice(tail),
        Mutation::Splice(i, v) => {
            let at = start + i % n;
            b.splice(at..at + 1, v.iter().copied());
        }
    }
    b
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn mutated_states_are_refused(which in 0..3usize, m in mutation(), anywhere in any::<bool>()) {
        let s = &subjects()[which];
        let start = if anywhere { 0 } else { payload_start(s) };
        offer(s, &apply(&m, &s.bytes, start), false);
    }

    #[test]
    fn forged_states_are_refused_or_harmless(which in 0..3usize, m in mutation()) {
        let s = &subjects()[which];
        let forged = resealed(s, apply(&m, &s.bytes, payload_start(s)));
        offer(s, &forged, true);
    }

    #[test]
    fn arbitrary_bytes_are_refused(bytes in prop::collection::vec(any::<u8>(), 0..512), which in 0..3usize) {
        offer(&subjects()[which], &bytes, false);
    }
}

#[test]
fn an_untouched_state_is_accepted_and_its_bytes_round_trip() {
    for s in subjects() {
        let i = s.fmu.instantiate("round trip");
        let state = i.deserialize(&s.bytes).expect("own bytes deserialize");
        assert_eq!(i.serialize(state), s.bytes);
        continue_from(&i, state, s.info);
    }
}

#[test]
fn the_other_fmus_states_are_refused() {
    for s in subjects() {
        for other in subjects().iter().filter(|o| o.info.guid != s.info.guid) {
            offer(s, &other.bytes, false);
            offer(s, &resealed(s, other.bytes.clone()), false);
        }
    }
}

/// Single-byte overwrites at 256 positions spread over the payload, digest recomputed: refused, or
/// a state that steps with finite outputs or fails cleanly (the crash of a crafted 2³² × 2³²
/// matrix and the hang of a sign-flipped pressure among them).
#[test]
fn forged_bytes_across_a_state_are_refused_or_harmless() {
    for s in subjects() {
        let start = payload_start(s);
        let stride = ((s.bytes.len() - start) / 256).max(1);
        for at in (start..s.bytes.len()).step_by(stride) {
            for v in [0x00, 0xff, s.bytes[at] ^ 0x80] {
                let mut b = s.bytes.clone();
                b[at] = v;
                offer(s, &resealed(s, b), true);
            }
        }
    }
}

/// A state whose payload is changed in a value the model reads (a NaN time) but resealed.
#[test]
fn a_state_with_a_nan_time_is_refused() {
    for s in subjects() {
        let i = s.fmu.instantiate("nan");
        i.initialize();
        let state = i.get_state();
        let bytes = i.serialize(state);
        // Core { state, time, .. }: the time follows the one-byte state tag.
        let at = payload_start(s) + 1;
        let mut b = bytes.clone();
        b[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert_eq!(i.deserialize(&resealed(s, b)).unwrap_err(), ERROR);
        assert!(
            i.log.last().contains("instance.time: NaN"),
            "{}",
            i.log.last()
        );
    }
}

/// postcard's unsigned varint.
fn varint(mut v: u64) -> Vec<u8> {
    let mut out = Vec::new();
    while v >= 0x80 {
        out.push((v as u8) | 0x80);
        v >>= 7;
    }
    out.push(v as u8);
    out
}

/// Every saved 4 x 4 matrix of the arm rewritten as 2³² x 2³² with no data, resealed: nalgebra
/// accepted these (2⁶⁴ wraps to 0) and the next step read memory that was not there.
#[test]
fn a_4x4_matrix_rewritten_as_2_to_32_squared_is_refused() {
    let s = &release_subjects()[1];
    assert_eq!(s.info.name, "FlexibleArm");
    let b = &s.bytes;
    let mut found = 0;
    for at in payload_start(s)..b.len() - 131 {
        if b[at] == 16 && b[at + 129] == 4 && b[at + 130] == 4 {
            let huge = varint(1 << 32);
            let mut forged = b[..at].to_vec();
            forged.push(0);
            forged.extend_from_slice(&huge);
            forged.extend_from_slice(&huge);
            forged.extend_from_slice(&b[at + 131..]);
            let i = s.fmu.instantiate("matrix");
            assert_eq!(i.deserialize(&resealed(s, forged)).err(), Some(ERROR));
            assert!(
                i.log.last().contains("matrix with 0 elements"),
                "{}",
                i.log.last()
            );
            found += 1;
        }
    }
    assert!(found >= 6, "{found} 4 x 4 matrices in the state");
}

/// Every small count in the payload (a length, a dimension, a layout size) raised by 2³²,
/// resealed: refused, or a state that steps cleanly (the solver's raised size asked for 412 GB).
#[test]
fn counts_raised_by_2_to_32_are_refused_or_harmless() {
    for s in release_subjects() {
        let b = &s.bytes;
        for at in payload_start(s)..b.len() {
            if (1..=40).contains(&b[at]) {
                let mut forged = b[..at].to_vec();
                forged.extend_from_slice(&varint(u64::from(b[at]) + (1 << 32)));
                forged.extend_from_slice(&b[at + 1..]);
                offer(s, &resealed(s, forged), true);
            }
        }
    }
}
