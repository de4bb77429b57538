//! The documentation and reference material of the FMI 3.0 archives beside the FMI 2.0 ones:
//! each version's own page (FMI 3.0 function names on the 3.0 page, none of FMI 2.0's), the icon
//! where each version puts it, and the FMI-LS-REF material identical in both.

use crate::common;

use std::{collections::BTreeMap, io::Read, path::Path};

/// Every entry of the archive at `path` whose name starts with `prefix`, with its bytes.
fn entries(path: &Path, prefix: &str) -> BTreeMap<String, Vec<u8>> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(path).unwrap())
        .unwrap_or_else(|e| panic!("{}: not a zip archive: {e}", path.display()));
    let mut out = BTreeMap::new();
    for k in 0..archive.len() {
        let mut entry = archive.by_index(k).unwrap();
        if entry.name().starts_with(prefix) {
            let mut bytes = Vec::new();
            entry.read_to_end(&mut bytes).unwrap();
            out.insert(entry.name().to_string(), bytes);
        }
    }
    out
}

fn page(path: &Path) -> String {
    let html = entries(path, "documentation/index.html").remove("documentation/index.html");
    String::from_utf8(html.unwrap_or_else(|| panic!("{}: no documentation/index.html", path.display()))).unwrap()
}

#[test]
fn fmi3_archives_carry_their_own_page_and_the_same_reference_material() {
    for id in common::MODELS {
        let (two, three) = (common::fmu_path(id), common::fmu3_path(id));
        let (page2, page3) = (page(&two), page(&three));
        assert!(page2.contains("<code>fmi2DoStep</code>") && !page2.contains("fmi3DoStep"), "{id}: 2.0 page");
        for must in
            ["<code>fmi3DoStep</code>", "fmi3UpdateDiscreteStates", "fmi3GetAdjointDerivative", "instantiationToken"]
        {
            assert!(page3.contains(must), "{id}: the FMI 3.0 archive's page has no {must}");
        }
        assert!(!page3.contains("<code>fmi2DoStep</code>"), "{id}: the FMI 3.0 archive carries the FMI 2.0 page");

        // FMI 2.0 §2.3 model.png, FMI 3.0 §2.4.9 terminalsAndIcons/icon.png: the same image, beside
        // the terminals (tests/python/test_fmi3_terminals.py checks them).
        let icon2 = entries(&two, "model.png").remove("model.png").expect("model.png in the 2.0 archive");
        let icons3 = entries(&three, "terminalsAndIcons/");
        let want = ["terminalsAndIcons/icon.png", "terminalsAndIcons/terminalsAndIcons.xml"];
        assert_eq!(icons3.keys().collect::<Vec<_>>(), want, "{id}");
        assert!(icons3["terminalsAndIcons/icon.png"] == icon2, "{id}: the icons differ");
        assert!(entries(&three, "model.png").is_empty(), "{id}: FMI 3.0 has no model.png");

        // FMI-LS-REF covers both versions alike: the same files, byte for byte.
        let dir = "extra/org.fmi-standard.fmi-ls-ref/";
        let (ref2, ref3) = (entries(&two, dir), entries(&three, dir));
        assert!(ref2.contains_key(&format!("{dir}fmi-ls-manifest.xml")), "{id}: no FMI-LS-REF manifest");
        assert_eq!(ref2.keys().collect::<Vec<_>>(), ref3.keys().collect::<Vec<_>>(), "{id}: FMI-LS-REF files");
        assert!(ref2 == ref3, "{id}: the FMI-LS-REF files differ between the versions");
        println!("{id}: own 3.0 page, icon at terminalsAndIcons/icon.png, {} FMI-LS-REF files as in 2.0", ref3.len());
    }
}
