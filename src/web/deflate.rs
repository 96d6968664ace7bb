//! Share links' deflate step in the page: the browser's `CompressionStream` and
//! `DecompressionStream` in raw deflate, the format `miniz_oxide` writes natively, so the
//! page's module carries no deflater of its own (15 KB of its gzipped download).

use crate::scene::share::{self, Decoded, DAMAGED};
use crate::scene::Scene;
use wasm_bindgen::prelude::*;
use wasm_bindgen::JsCast;
use wasm_bindgen_futures::JsFuture;

// web-sys has these only behind its unstable APIs; the page needs just their constructors.
#[wasm_bindgen]
extern "C" {
    type CompressionStream;
    #[wasm_bindgen(constructor, catch)]
    fn new(format: &str) -> Result<CompressionStream, JsValue>;

    type DecompressionStream;
    #[wasm_bindgen(constructor, catch)]
    fn new(format: &str) -> Result<DecompressionStream, JsValue>;
}

const FORMAT: &str = "deflate-raw";

/// `bytes` piped through `stream` (a `{readable, writable}` pair). A link's payload is at
/// most 12 KB (`share::MAX_LINK_CHARS` of base64), so even a deflate bomb inflates to a few
/// MB before `share::Unpacked::read` refuses it.
async fn through(bytes: &[u8], stream: &JsValue) -> Result<Vec<u8>, JsValue> {
    let mut copy = bytes.to_vec();
    let source = web_sys::Response::new_with_opt_u8_array(Some(&mut copy))?;
    let body = source
        .body()
        .ok_or("a response made from bytes has a body")?;
    let piped = body.pipe_through(stream.unchecked_ref());
    let out = web_sys::Response::new_with_opt_readable_stream(Some(&piped))?;
    let buffer = JsFuture::from(out.array_buffer()?).await?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}

/// The share string of `scene`, as `share::encode` writes it natively; refused in words
/// where the browser cannot deflate.
pub async fn encode(scene: &Scene) -> Result<String, String> {
    let stream = CompressionStream::new(FORMAT)
        .map_err(|_| "this browser cannot make share links (it has no CompressionStream)")?;
    let deflated = through(&share::payload(scene), &stream)
        .await
        .map_err(|e| format!("the browser could not deflate the scene ({e:?})"))?;
    Ok(share::link_of(&deflated))
}

/// What `share::decode` reads natively: never fails, and says what it changed.
pub async fn decode(text: &str) -> Decoded {
    let link = share::unpack(text);
    let inflated = match link.deflated() {
        None => Err(DAMAGED.into()),
        Some(bytes) => match DecompressionStream::new(FORMAT) {
            Ok(stream) => through(bytes, &stream).await.map_err(|_| DAMAGED.into()),
            Err(_) => Err(
                "This browser cannot unpack share links (it has no DecompressionStream); showing the default scene."
                    .into(),
            ),
        },
    };
    link.read(inflated)
}
