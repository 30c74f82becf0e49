//! FMU states (`fmi2GetFMUstate` and friends): a snapshot of everything that affects the future,
//! handed to the importer as an opaque pointer and checked when it comes back.

use crate::instance_core::{Core, Stale};
use crate::probe;
use crate::variables::SetPhase;
use crate::{Context, Model, Silent};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// Everything an instance needs to continue bit-identically from where it was.
#[derive(Clone, Serialize, Deserialize)]
pub struct Snapshot<M> {
    pub(crate) core: Core,
    pub(crate) model: Option<M>,
}

/// The snapshots an instance handed out; a pointer not in here is refused, not dereferenced.
pub(crate) struct SnapshotRegistry<M> {
    live: Vec<*mut Snapshot<M>>,
}

impl<M> Default for SnapshotRegistry<M> {
    fn default() -> Self {
        SnapshotRegistry { live: Vec::new() }
    }
}

// The raw pointers are owned boxes of this instance only.
unsafe impl<M: Send> Send for SnapshotRegistry<M> {}

impl<M: Model> SnapshotRegistry<M> {
    /// Stores `snapshot` in `slot` if it is one of ours, else in a new box; returns the pointer.
    pub fn put(&mut self, slot: *mut Snapshot<M>, snapshot: Snapshot<M>) -> *mut Snapshot<M> {
        if let Some(p) = self.find(slot) {
            // SAFETY: `p` is a live box created below and not yet freed.
            unsafe { *p = snapshot };
            return p;
        }
        let p = Box::into_raw(Box::new(snapshot));
        self.live.push(p);
        p
    }

    pub fn get(&self, p: *mut Snapshot<M>) -> Result<&Snapshot<M>, String> {
        // SAFETY: only live boxes of this registry are dereferenced.
        self.find(p).map(|p| unsafe { &*p }).ok_or_else(unknown)
    }

    pub fn free(&mut self, p: *mut Snapshot<M>) -> Result<(), String> {
        let i = self.live.iter().position(|&q| q == p).ok_or_else(unknown)?;
        // SAFETY: the pointer came from Box::into_raw and is removed from the registry here.
        drop(unsafe { Box::from_raw(self.live.swap_remove(i)) });
        Ok(())
    }

    fn find(&self, p: *mut Snapshot<M>) -> Option<*mut Snapshot<M>> {
        self.live.iter().copied().find(|&q| q == p && !p.is_null())
    }
}

impl<M> Drop for SnapshotRegistry<M> {
    fn drop(&mut self) {
        for &p in &self.live {
            // SAFETY: every pointer in the registry is a live box owned by it.
            drop(unsafe { Box::from_raw(p) });
        }
    }
}

fn unknown() -> String {
    "the FMU state was not created by this instance or was already freed".into()
}

/// The serialized form: a header naming the model and the format's version, the model's GUID
/// (bytes of another model or another version are refused), the SHA-256 digest of the payload
/// (any change to it is refused), the payload (postcard).
fn header<M: Model>() -> Vec<u8> {
    format!("{} FMU state v3\n", M::info().name).into_bytes()
}

fn digest(payload: &[u8]) -> [u8; 32] {
    Sha256::digest(payload).into()
}

pub fn serialize<M: Model>(snapshot: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let payload = postcard::to_allocvec(snapshot)
        .map_err(|e| format!("cannot serialize the FMU state: {e}"))?;
    let mut bytes = header::<M>();
    bytes.extend_from_slice(M::info().guid.as_bytes());
    bytes.extend_from_slice(&digest(&payload));
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

/// Any bytes: a state this model serialized, or an error saying why not. Nothing is used
/// before the digest matched, the payload decoded to its end and the state passed [`validate`].
pub fn deserialize<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let guid = M::info().guid.as_bytes();
    let body = bytes
        .strip_prefix(header::<M>().as_slice())
        .and_then(|b| b.strip_prefix(guid))
        .ok_or("these bytes are not a serialized FMU state of this model and version")?;
    let (sum, payload) = body
        .split_first_chunk::<32>()
        .ok_or("the serialized FMU state is truncated")?;
    if *sum != digest(payload) {
        return Err("the serialized FMU state is corrupt (its SHA-256 digest does not match: changed, truncated or extended bytes)".into());
    }
    let (snapshot, rest) = postcard::take_from_bytes::<Snapshot<M>>(payload)
        .map_err(|e| format!("corrupt serialized FMU state: {e}"))?;
    if !rest.is_empty() {
        return Err(format!(
            "corrupt serialized FMU state: {} bytes after its end",
            rest.len()
        ));
    }
    validate(&snapshot).map_err(|e| format!("invalid serialized FMU state: {e}"))?;
    Ok(snapshot)
}

/// What a decoded state must be before an instance may continue from it: every number finite,
/// every matrix consistent, one value per variable, each parameter and input in its range, and
/// a model of the shape its parameters build (unless it will be built again before use).
fn validate<M: Model>(snapshot: &Snapshot<M>) -> Result<(), String> {
    let info = M::info();
    let values = &snapshot.core.values;
    if values.len() != info.variables.len() {
        return Err(format!(
            "{} values for {} variables",
            values.len(),
            info.variables.len()
        ));
    }
    probe::check(&snapshot.core, "instance")?;
    if !snapshot.core.held_is_valid() {
        return Err(format!(
            "the time held, {} s, is not one a step too short to integrate leaves",
            snapshot.core.held
        ));
    }
    for v in info.variables {
        if v.settable(SetPhase::BeforeStart) {
            v.check(values.get(v.vr)).map_err(|e| e.to_string())?;
        }
    }
    let Some(model) = &snapshot.model else {
        return Ok(());
    };
    let shape = probe::check(model, "model")?;
    if snapshot.core.stale == Stale::Everything {
        return Ok(());
    }
    // A throwaway build, to compare against: silent, so it logs nothing in the importer's name.
    let ctx = Context::new(&Silent, None, snapshot.core.experiment, snapshot.core.time);
    let fresh = M::initialize(&mut values.clone(), &ctx)
        .map_err(|e| format!("its parameters do not build the model: {e}"))?;
    if shape != probe::check(&fresh, "model")? {
        return Err("the model's dimensions differ from those its parameters give".into());
    }
    model.validate(&fresh).map_err(|e| e.to_string())
}
