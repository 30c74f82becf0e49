//! FMU states (`fmi2GetFMUstate` and friends): a snapshot of everything that affects the future,
//! handed to the importer as an opaque pointer and checked when it comes back.

use crate::instance_core::{Core, Stale};
use crate::probe;
use crate::variables::SetPhase;
use crate::{Context, Error, Model, Silent};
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

    pub fn get(&self, p: *mut Snapshot<M>) -> Result<&Snapshot<M>, Error> {
        // SAFETY: only live boxes of this registry are dereferenced.
        self.find(p)
            .map(|p| unsafe { &*p })
            .ok_or(Error::UnknownFmuState)
    }

    pub fn free(&mut self, p: *mut Snapshot<M>) -> Result<(), Error> {
        let i = self
            .live
            .iter()
            .position(|&q| q == p)
            .ok_or(Error::UnknownFmuState)?;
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

/// The serialized form: a header naming the model and the format's version, the model's GUID
/// (bytes of another model or another version are refused), the SHA-256 digest of the payload
/// (any change to it is refused), the payload (postcard).
fn header<M: Model>() -> Vec<u8> {
    format!("{} FMU state v4\n", M::info().name).into_bytes()
}

fn digest(payload: &[u8]) -> [u8; 32] {
    Sha256::digest(payload).into()
}

pub fn serialize<M: Model>(snapshot: &Snapshot<M>) -> Result<Vec<u8>, Error> {
    let payload = postcard::to_allocvec(snapshot).map_err(Error::FmuStateEncode)?;
    let mut bytes = header::<M>();
    bytes.extend_from_slice(M::info().guid.as_bytes());
    bytes.extend_from_slice(&digest(&payload));
    bytes.extend_from_slice(&payload);
    Ok(bytes)
}

/// Any bytes: a state this model serialized, or an error saying why not. Nothing is used
/// before the digest matched, the payload decoded to its end and the state passed [`validate`].
pub fn deserialize<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, Error> {
    let guid = M::info().guid.as_bytes();
    let body = bytes
        .strip_prefix(header::<M>().as_slice())
        .and_then(|b| b.strip_prefix(guid))
        .ok_or(Error::NotAnFmuState)?;
    let (sum, payload) = body
        .split_first_chunk::<32>()
        .ok_or(Error::FmuStateTruncated)?;
    if *sum != digest(payload) {
        return Err(Error::FmuStateDigest);
    }
    let (snapshot, rest) =
        postcard::take_from_bytes::<Snapshot<M>>(payload).map_err(Error::FmuStateDecode)?;
    if !rest.is_empty() {
        return Err(Error::FmuStateTrailing(rest.len()));
    }
    validate(&snapshot).map_err(|e| Error::InvalidFmuState(Box::new(e)))?;
    Ok(snapshot)
}

/// What a decoded state must be before an instance may continue from it: every number finite,
/// every matrix consistent, one value per variable, each parameter and input in its range, and
/// a model of the shape its parameters build (unless it will be built again before use).
fn validate<M: Model>(snapshot: &Snapshot<M>) -> Result<(), Error> {
    let info = M::info();
    let values = &snapshot.core.values;
    if values.len() != info.variables.len() {
        return Err(Error::ValueCount {
            values: values.len(),
            variables: info.variables.len(),
        });
    }
    probe::check(&snapshot.core, "instance")?;
    if !snapshot.core.held_is_valid() {
        return Err(Error::HeldTime(snapshot.core.held));
    }
    for v in info.variables {
        if v.settable(SetPhase::BeforeStart) {
            v.check(values.get(v.vr))?;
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
    let fresh = M::initialize(&mut values.clone(), &ctx).map_err(Error::ParametersDoNotBuild)?;
    if shape != probe::check(&fresh, "model")? {
        return Err(Error::ShapeDiffers);
    }
    Ok(model.validate(&fresh)?)
}
