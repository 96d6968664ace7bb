//! The README's settings table is the settings registry, word for word.

use tidepool::app::settings::readme_table;

const START: &str =
    "<!-- settings table: made from the registry; `cargo test --test readme` holds it -->";
const END: &str = "<!-- end of settings table -->";

#[test]
fn the_readme_settings_table_is_the_registry() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md");
    let readme = std::fs::read_to_string(&path).unwrap();
    let (Some(a), Some(b)) = (readme.find(START), readme.find(END)) else {
        panic!("README.md lacks the settings table markers:\n{START}\n…\n{END}");
    };
    let table = readme[a + START.len()..b].trim();
    let expected = readme_table();
    if std::env::var_os("TIDEPOOL_BLESS").is_some() {
        let fresh = format!("{}{START}\n{}{}", &readme[..a], expected, &readme[b..]);
        std::fs::write(&path, fresh).unwrap();
        return;
    }
    assert!(
        table == expected.trim(),
        "README.md's settings table differs from the registry; \
         `TIDEPOOL_BLESS=1 cargo test --test readme` rewrites it. Expected:\n{expected}"
    );
}
