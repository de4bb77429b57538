//! The `.fmu` archive: `modelDescription.xml`, `binaries/<platform>/<id>.<ext>`, `documentation/`.

use std::{fs::File, io::Write, path::Path};

use zip::{write::SimpleFileOptions, CompressionMethod, DateTime, ZipWriter};

/// FMI 2.0 platform folder and shared-library extension of the build host.
pub fn platform() -> (&'static str, &'static str) {
    if cfg!(target_os = "windows") {
        ("win64", "dll")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "dylib")
    } else {
        ("linux64", "so")
    }
}

/// The file cargo writes for cdylib `name`.
pub fn library_file_name(name: &str) -> String {
    let (_, ext) = platform();
    if cfg!(target_os = "windows") {
        format!("{name}.{ext}")
    } else {
        format!("lib{name}.{ext}")
    }
}

/// Writes a deterministic archive (fixed timestamps, fixed order).
pub fn write_fmu(path: &Path, id: &str, xml: &str, library: &Path, documentation: &str) -> Result<(), String> {
    let binary = std::fs::read(library).map_err(|e| format!("{}: {e}", library.display()))?;
    let (platform, ext) = platform();
    let file = File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(DateTime::default());
    let entries: [(String, &[u8]); 3] = [
        ("modelDescription.xml".into(), xml.as_bytes()),
        (format!("binaries/{platform}/{id}.{ext}"), &binary),
        ("documentation/index.html".into(), documentation.as_bytes()),
    ];
    let err = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    for (name, data) in entries {
        zip.start_file(name, options.unix_permissions(0o644)).map_err(|e| err(&e))?;
        zip.write_all(data).map_err(|e| err(&e))?;
    }
    zip.finish().map_err(|e| err(&e))?;
    Ok(())
}
