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

/// What a loop's exit condition reads, as Mesa's lavapipe judges whether to specialise a
/// pipeline on it: constants, loop counters (local variables), uniforms read at fixed offsets,
/// or anything else (a storage buffer, an argument, a call's result, a uniform array read at
/// a varying index). Ordered so that `max` combines two. A call is not followed into its
/// callee, so a helper that returns a uniform alone would pass unseen.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Debug)]
enum Source {
    Fixed,
    Uniform,
    Varying,
}

fn source(module: &naga::Module, f: &naga::Function, e: naga::Handle<naga::Expression>) -> Source {
    use naga::Expression as E;
    let of = |e| source(module, f, e);
    match f.expressions[e] {
        E::Literal(_) | E::Constant(_) | E::ZeroValue(_) | E::LocalVariable(_) => Source::Fixed,
        E::GlobalVariable(g) if module.global_variables[g].space == naga::AddressSpace::Uniform => {
            Source::Uniform
        }
        E::Load { pointer } => of(pointer),
        E::AccessIndex { base, .. }
        | E::Swizzle { vector: base, .. }
        | E::Splat { value: base, .. } => of(base),
        E::Access { base, index } if of(index) == Source::Fixed => of(base),
        E::Unary { expr, .. } | E::As { expr, .. } => of(expr),
        E::Binary { left, right, .. } => of(left).max(of(right)),
        E::Select {
            condition,
            accept,
            reject,
        } => of(condition).max(of(accept)).max(of(reject)),
        E::Compose { ref components, .. } => components
            .iter()
            .map(|&c| of(c))
            .max()
            .unwrap_or(Source::Fixed),
        E::Math {
            arg,
            arg1,
            arg2,
            arg3,
            ..
        } => [Some(arg), arg1, arg2, arg3]
            .into_iter()
            .flatten()
            .map(of)
            .max()
            .unwrap_or(Source::Fixed),
        _ => Source::Varying,
    }
}

/// The exit conditions of every loop in `block` whose condition reads uniforms and nothing
/// that varies: a `for`'s or `while`'s test (an `if` at the top of the body that breaks) and
/// a `break if`.
fn uniform_exits(
    module: &naga::Module,
    f: &naga::Function,
    block: &naga::Block,
    out: &mut Vec<String>,
) {
    use naga::Statement as S;
    let breaks = |b: &naga::Block| b.iter().any(|s| matches!(s, S::Break));
    for statement in block.iter() {
        match statement {
            S::Loop {
                body,
                continuing,
                break_if,
            } => {
                let exits = body.iter().filter_map(|s| match s {
                    S::If {
                        condition,
                        accept,
                        reject,
                    } if breaks(accept) || breaks(reject) => Some(*condition),
                    _ => None,
                });
                for condition in exits.chain(*break_if) {
                    if source(module, f, condition) == Source::Uniform {
                        out.push(format!("{} (a loop)", f.name.as_deref().unwrap_or("?")));
                    }
                }
                uniform_exits(module, f, body, out);
                uniform_exits(module, f, continuing, out);
            }
            S::Block(b) => uniform_exits(module, f, b, out),
            S::If { accept, reject, .. } => {
                uniform_exits(module, f, accept, out);
                uniform_exits(module, f, reject, out);
            }
            S::Switch { cases, .. } => {
                for case in cases {
                    uniform_exits(module, f, &case.body, out);
                }
            }
            _ => {}
        }
    }
}

fn loops_bounded_by_uniforms(source_text: &str) -> Vec<String> {
    let (module, _) = validate("loops", source_text);
    let mut out = Vec::new();
    let functions = module.functions.iter().map(|(_, f)| f);
    for f in functions.chain(module.entry_points.iter().map(|ep| &ep.function)) {
        uniform_exits(&module, f, &f.body, &mut out);
    }
    out
}

/// No loop in any shader stops on uniforms alone. Mesa 22's lavapipe (the adapter the tests
/// and the CLI run on here) specialises a pipeline on the uniforms that bound its loops, and
/// where that unrolls a loop it compiles the pipeline again every time it is bound: the
/// obstacles' loop, bounded by `obstacles.count`, made every scene with obstacles ten times
/// slower there. Such a bound is read through a value that varies (`obstacle_count`).
#[test]
fn no_loop_stops_on_uniforms_alone() {
    let found: Vec<String> = all()
        .iter()
        .flat_map(|m| {
            loops_bounded_by_uniforms(&m.source())
                .into_iter()
                .map(move |l| format!("{}: {l}", m.label))
        })
        .collect();
    assert!(found.is_empty(), "{}", found.join("\n"));

    let caught = "struct U { count: u32 }
        @group(0) @binding(0) var<uniform> u: U;
        @group(0) @binding(1) var<storage, read_write> out: array<u32>;
        @compute @workgroup_size(1) fn main() {
            for (var k = 0u; k < u.count; k++) { out[k] = k; }
            var n = 0u;
            loop { n++; continuing { break if n >= u.count + 1u; } }
            for (var k = 0u; k < u.count + arrayLength(&out); k++) { out[k] = 0u; }
        }";
    assert_eq!(loops_bounded_by_uniforms(caught).len(), 2, "{caught}");
}
