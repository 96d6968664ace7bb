//! The settings table of docs/SETTINGS.md is the settings registry, word for word.

use tidepool::app::registry::settings_table;

const START: &str =
    "<!-- settings table: made from the registry; `cargo test --test it settings_table::` holds it -->";
const END: &str = "<!-- end of settings table -->";

#[test]
fn the_settings_doc_is_the_registry() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/SETTINGS.md");
    let doc = std::fs::read_to_string(&path).unwrap();
    let (Some(a), Some(b)) = (doc.find(START), doc.find(END)) else {
        panic!("docs/SETTINGS.md lacks the settings table markers:\n{START}\n…\n{END}");
    };
    let table = doc[a + START.len()..b].trim();
    let expected = settings_table();
    if std::env::var_os("TIDEPOOL_BLESS").is_some() {
        let fresh = format!("{}{START}\n{}{}", &doc[..a], expected, &doc[b..]);
        std::fs::write(&path, fresh).unwrap();
        return;
    }
    assert!(
        table == expected.trim(),
        "docs/SETTINGS.md's settings table differs from the registry; \
         `TIDEPOOL_BLESS=1 cargo test --test it settings_table::` rewrites it. Expected:\n{expected}"
    );
}
