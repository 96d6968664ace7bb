//! Things built once per device and shared after: shader compilation and pipeline creation
//! cost far more than allocating buffers, so a new scene or particle count must not repeat
//! them.

use std::any::{Any, TypeId};
use std::collections::HashMap;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex};

/// What the cache can hold. wgpu objects are `Send + Sync` natively but not on the web.
#[cfg(not(target_arch = "wasm32"))]
pub trait Cacheable: Any + Send + Sync {}
#[cfg(not(target_arch = "wasm32"))]
impl<T: Any + Send + Sync> Cacheable for T {}
#[cfg(target_arch = "wasm32")]
pub trait Cacheable: Any {}
#[cfg(target_arch = "wasm32")]
impl<T: Any> Cacheable for T {}

/// An `Arc<T>` of the key's type.
#[cfg(not(target_arch = "wasm32"))]
type Entry = Box<dyn Any + Send + Sync>;
#[cfg(target_arch = "wasm32")]
type Entry = Box<dyn Any>;

#[derive(Default)]
pub struct Cache {
    entries: Mutex<HashMap<(TypeId, u64), Entry>>,
}

impl Cache {
    pub fn get<T: Cacheable>(
        &self,
        device: &wgpu::Device,
        variant: impl Hash,
        make: impl FnOnce(&wgpu::Device) -> T,
    ) -> Arc<T> {
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        variant.hash(&mut hasher);
        let key = (TypeId::of::<T>(), hasher.finish());
        let mut entries = self.entries.lock().unwrap_or_else(|e| e.into_inner());
        let entry = entries
            .entry(key)
            .or_insert_with(|| Box::new(Arc::new(make(device))) as Entry);
        entry
            .downcast_ref::<Arc<T>>()
            .cloned()
            .unwrap_or_else(|| unreachable!("the key holds the entry's type"))
    }

    pub fn len(&self) -> usize {
        self.entries.lock().map_or(0, |e| e.len())
    }
}
