//! Every `.wgsl` file parses and validates under plain WebGPU (no extra capabilities), and the
//! Rust uniform structs match their WGSL declarations field by field.

use naga::valid::{Capabilities, ValidationFlags, Validator};
use std::path::{Path, PathBuf};
use tidepool::gpu::layout::GpuLayout;
use tidepool::gpu::minify::minify;
use tidepool::gpu::shader::{ComputeEntry, Declared, DrawEntry};
use tidepool::render::shaders::DRAWS;
use tidepool::shaders::all;
use tidepool::sim::layout::{BitonicParams, PickParams, ScanParams, SimParams, SortParams};
use tidepool::sim::shaders::ENTRIES;

fn wgsl_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            wgsl_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "wgsl") {
            out.push(path);
        }
    }
}

fn validate(label: &str, source: &str) -> (naga::Module, naga::valid::ModuleInfo) {
    let module = naga::front::wgsl::parse_str(source)
        .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(source)));
    let info = Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(&module)
        .unwrap_or_else(|e| panic!("{label}: {}", e.emit_to_string(source)));
    (module, info)
}

#[test]
fn every_wgsl_file_is_in_a_validated_module() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files = Vec::new();
    wgsl_files(&root, &mut files);
    assert!(!files.is_empty());
    for file in files {
        let rel = file
            .strip_prefix(&root)
            .unwrap()
            .to_str()
            .unwrap()
            .replace('\\', "/");
        let on_disk = std::fs::read_to_string(&file).unwrap();
        let modules = all();
        let used: Vec<_> = modules
            .iter()
            .filter(|m| {
                m.files
                    .iter()
                    .any(|(p, text)| *p == rel && *text == minify(&on_disk))
            })
            .collect();
        assert!(!used.is_empty(), "{rel} is not part of any shader module");
        for m in used {
            validate(m.label, &m.source());
        }
    }
}

fn check_layout<T: GpuLayout>() {
    let size = std::mem::size_of::<T>();
    let mut found = false;
    for m in all() {
        let source = m.source();
        let (module, _) = validate(m.label, &source);
        for (_, ty) in module.types.iter() {
            if ty.name.as_deref() != Some(T::WGSL_NAME) {
                continue;
            }
            let naga::TypeInner::Struct { members, span } = &ty.inner else {
                panic!("{} is not a struct in {}", T::WGSL_NAME, m.label);
            };
            found = true;
            assert_eq!(*span as usize, size, "{} size in {}", T::WGSL_NAME, m.label);
            let rust = T::fields();
            assert_eq!(members.len(), rust.len(), "{} field count", T::WGSL_NAME);
            for (i, (member, (name, offset, field_size))) in members.iter().zip(rust).enumerate() {
                assert_eq!(
                    member.name.as_deref(),
                    Some(name),
                    "{} field {i}",
                    T::WGSL_NAME
                );
                assert_eq!(
                    member.offset as usize,
                    offset,
                    "{}.{name} offset",
                    T::WGSL_NAME
                );
                let wgsl_size = module.types[member.ty].inner.size(module.to_ctx()) as usize;
                assert_eq!(wgsl_size, field_size, "{}.{name} size", T::WGSL_NAME);
            }
        }
    }
    assert!(found, "{} is declared in no shader", T::WGSL_NAME);
}

#[test]
fn gpu_layout_matches_wgsl() {
    check_layout::<SimParams>();
    check_layout::<SortParams>();
    check_layout::<ScanParams>();
    check_layout::<BitonicParams>();
    check_layout::<PickParams>();
    check_layout::<tidepool::sim::layout::Obstacles>();
    check_layout::<tidepool::sim::layout::ObstacleGpu>();
    check_layout::<tidepool::sim::gpu::solve::SolveState>();
    check_layout::<tidepool::render::uniforms::ViewUniforms>();
    check_layout::<tidepool::render::uniforms::FluidUniforms>();
    check_layout::<tidepool::render::uniforms::FilterStep>();
    check_layout::<tidepool::render::uniforms::VolumeUniforms>();
    check_layout::<tidepool::render::fluid::anisotropy::Ellipsoid>();
    check_layout::<tidepool::render::fluid::anisotropy::AnisotropyParams>();
    check_layout::<tidepool::render::fluid::whitewater::Diffuse>();
    check_layout::<tidepool::render::fluid::whitewater::WhitewaterParams>();
}

/// What `e`'s entry points bind between them, `(group, slot, name)`, as naga finds their
/// code using them.
fn used_bindings(e: &impl Declared) -> Vec<(u32, u32, String)> {
    let label = e.label();
    let (module, info) = validate(&label, &e.module().source());
    let mut used = Vec::new();
    for name in e.entry_points() {
        let index = module
            .entry_points
            .iter()
            .position(|ep| ep.name == name)
            .unwrap_or_else(|| panic!("{label}: no entry point {name}"));
        let uses = info.get_entry_point(index);
        used.extend(
            module
                .global_variables
                .iter()
                .filter(|(handle, _)| !uses[*handle].is_empty())
                .filter_map(|(_, var)| {
                    let b = var.binding.as_ref()?;
                    Some((b.group, b.binding, var.name.clone().unwrap_or_default()))
                }),
        );
    }
    used.sort();
    used.dedup();
    used
}

fn declared(e: &impl Declared) -> Vec<(u32, u32, String)> {
    let mut declared: Vec<(u32, u32, String)> = e
        .all()
        .map(|(slot, name)| (0, *slot, name.to_string()))
        .collect();
    declared.sort();
    declared
}

/// Every pipeline's bindings, declared once in Rust by name (a compute entry point's, a
/// draw's vertex and fragment stages' between them), are exactly the ones its WGSL uses,
/// slot for slot and name for name: a pipeline whose Rust and WGSL disagree fails here, not
/// at bind-group creation on a GPU.
#[test]
fn every_pipeline_declares_the_bindings_its_wgsl_uses() {
    let computes = [ENTRIES, tidepool::render::shaders::ENTRIES].concat();
    assert!(!computes.is_empty() && !DRAWS.is_empty());
    let checked = computes
        .iter()
        .map(|e| (e.label(), declared(e), used_bindings(e)))
        .chain(
            DRAWS
                .iter()
                .map(|e| (e.label(), declared(e), used_bindings(e))),
        );
    let wrong: Vec<String> = checked
        .filter(|(_, declared, used)| declared != used)
        .map(|(label, declared, used)| {
            format!("{label}: declared {declared:?}, the WGSL uses {used:?}")
        })
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// Every entry point of every module is declared, so none is bound without a check: each
/// compute entry point by a [`ComputeEntry`], each vertex and fragment one by a draw.
#[test]
fn every_entry_point_is_declared() {
    let computes = [ENTRIES, tidepool::render::shaders::ENTRIES].concat();
    let mut named: Vec<(&str, &str)> = computes.iter().map(|e| (e.module.label, e.entry)).collect();
    for e in DRAWS {
        named.extend(e.entry_points().into_iter().map(|n| (e.module.label, n)));
    }
    let mut missing = Vec::new();
    for m in all() {
        let (module, _) = validate(m.label, &m.source());
        for ep in &module.entry_points {
            if !named.contains(&(m.label, ep.name.as_str())) {
                missing.push(format!("{} ({})", m.label, ep.name));
            }
        }
    }
    assert!(missing.is_empty(), "declared nowhere: {missing:?}");
}

/// The check can fail: a compute entry point declared with one binding renamed and one left
/// out, and a draw declared without its fragment stage's bindings, are caught.
#[test]
fn a_binding_declared_wrong_is_caught() {
    let real = tidepool::sim::shaders::PICK_MAIN;
    let wrong = ComputeEntry {
        bindings: &[&[(0, "pick"), (1, "positions")]],
        ..real
    };
    let used = used_bindings(&wrong);
    assert_ne!(declared(&wrong), used);
    assert_eq!(used.len(), real.all().count());

    let real = tidepool::render::shaders::FLOOR_SHADOWED;
    let wrong = DrawEntry {
        bindings: &[&[(0, "view")]],
        ..real
    };
    assert_ne!(declared(&wrong), used_bindings(&wrong));
    assert_eq!(declared(&real), used_bindings(&real));
}
