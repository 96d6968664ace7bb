//! Copies of GPU buffers on their way back to the CPU, never blocking a frame.

use bytemuck::Pod;

type MapSender = futures_channel::oneshot::Sender<Result<(), wgpu::BufferAsyncError>>;

/// A copy of a buffer on its way back to the CPU. It never blocks: a frame loop checks
/// [`Self::try_take`] each frame, and tests or the CLI [`Self::wait`] for it.
pub struct Readback<T> {
    staging: Option<crate::gpu::Buffer>,
    /// Held from [`Self::encode`] until [`Self::map`] hands it to the mapping callback.
    tx: Option<MapSender>,
    rx: futures_channel::oneshot::Receiver<Result<(), wgpu::BufferAsyncError>>,
    _item: std::marker::PhantomData<T>,
}

impl<T: Pod> Readback<T> {
    /// Copies the first `len` elements of `buffer` once the work submitted so far is done.
    pub fn start(
        device: &wgpu::Device,
        queue: &wgpu::Queue,
        buffer: &wgpu::Buffer,
        len: usize,
    ) -> Self {
        let mut encoder = device.create_command_encoder(&Default::default());
        let this = Self::encode(device, &mut encoder, buffer, len);
        queue.submit([encoder.finish()]);
        this.map()
    }

    /// Records the copy into `encoder`; call [`Self::map`] after submitting it.
    pub fn encode(
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        buffer: &wgpu::Buffer,
        len: usize,
    ) -> Self {
        let bytes = (len * std::mem::size_of::<T>()) as u64;
        let staging = (bytes > 0).then(|| {
            let staging = crate::gpu::staging(device, "readback", bytes);
            encoder.copy_buffer_to_buffer(buffer, 0, &staging, 0, bytes);
            staging
        });
        let (tx, rx) = futures_channel::oneshot::channel();
        let tx = if staging.is_some() {
            Some(tx)
        } else {
            let _ = tx.send(Ok(()));
            None
        };
        Self {
            staging,
            tx,
            rx,
            _item: std::marker::PhantomData,
        }
    }

    /// Asks for the mapping of a copy recorded with [`Self::encode`] and since submitted.
    pub fn map(mut self) -> Self {
        if let (Some(staging), Some(tx)) = (&self.staging, self.tx.take()) {
            staging.map_async(wgpu::MapMode::Read, .., move |r| {
                let _ = tx.send(r);
            });
        }
        self
    }

    /// The data, once the GPU has delivered it; `None` while it is still on its way.
    pub fn try_take(&mut self) -> Option<Result<Vec<T>, wgpu::BufferAsyncError>> {
        match self.rx.try_recv() {
            Ok(None) => None,
            Ok(Some(r)) => Some(r.and_then(|()| self.data())),
            Err(_) => Some(Err(wgpu::BufferAsyncError)),
        }
    }

    /// Waits for the data. Native callers' device is polled here; on the web the browser
    /// drives the mapping.
    pub async fn wait(self, _device: &wgpu::Device) -> Result<Vec<T>, wgpu::BufferAsyncError> {
        #[cfg(not(target_arch = "wasm32"))]
        let _ = _device.poll(wgpu::PollType::wait_indefinitely());
        let Self { staging, rx, .. } = self;
        rx.await.unwrap_or(Err(wgpu::BufferAsyncError))?;
        mapped_data(staging.as_deref())
    }

    fn data(&self) -> Result<Vec<T>, wgpu::BufferAsyncError> {
        mapped_data(self.staging.as_deref())
    }
}

fn mapped_data<T: Pod>(staging: Option<&wgpu::Buffer>) -> Result<Vec<T>, wgpu::BufferAsyncError> {
    let Some(staging) = staging else {
        return Ok(Vec::new());
    };
    let data = {
        let view = staging
            .get_mapped_range(..)
            .map_err(|_| wgpu::BufferAsyncError)?;
        bytemuck::pod_collect_to_vec(&view)
    };
    staging.unmap();
    Ok(data)
}

/// Copies `len` elements of `buffer` back to the CPU and waits for them.
pub async fn read_buffer<T: Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    buffer: &wgpu::Buffer,
    len: usize,
) -> Result<Vec<T>, wgpu::BufferAsyncError> {
    Readback::start(device, queue, buffer, len)
        .wait(device)
        .await
}

/// Every texel of `texture` (2D or 3D, `bytes_per_texel` each), x fastest, then y, then
/// layer, without the row padding a copy needs; waits for them.
pub async fn read_texture<T: Pod>(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    texture: &wgpu::Texture,
    bytes_per_texel: u32,
) -> Result<Vec<T>, wgpu::BufferAsyncError> {
    let size = texture.size();
    let row = size.width * bytes_per_texel;
    let padded = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
    let rows = size.height * size.depth_or_array_layers;
    let buffer = super::storage(device, "texture readback", u64::from(padded * rows));
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(size.height),
            },
        },
        size,
    );
    queue.submit([encoder.finish()]);
    let bytes: Vec<u8> = read_buffer(device, queue, &buffer, (padded * rows) as usize).await?;
    buffer.destroy();
    Ok(bytes
        .chunks(padded as usize)
        .flat_map(|r| bytemuck::pod_collect_to_vec::<u8, T>(&r[..row as usize]))
        .collect())
}
