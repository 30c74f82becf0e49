//! FMU states (`fmi2GetFMUstate` and friends): a snapshot of everything that affects the future,
//! handed to the importer as an opaque pointer and checked when it comes back.

use super::instance::Core;
use super::Model;
use serde::{Deserialize, Serialize};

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

/// The serialized form starts with a header naming the model's GUID, so bytes of another model
/// or another version are refused.
const HEADER: &[u8] = b"flexarm FMU state v1\n";

pub fn serialize<M: Model>(snapshot: &Snapshot<M>) -> Result<Vec<u8>, String> {
    let mut bytes = HEADER.to_vec();
    bytes.extend_from_slice(M::info().guid.as_bytes());
    postcard::to_extend(snapshot, bytes).map_err(|e| format!("cannot serialize the FMU state: {e}"))
}

pub fn deserialize<M: Model>(bytes: &[u8]) -> Result<Snapshot<M>, String> {
    let guid = M::info().guid.as_bytes();
    let body = bytes
        .strip_prefix(HEADER)
        .and_then(|b| b.strip_prefix(guid))
        .ok_or("these bytes are not a serialized FMU state of this model")?;
    postcard::from_bytes(body).map_err(|e| format!("corrupt serialized FMU state: {e}"))
}
