//! Each RIB request's effect on the scene: camera and frame requests,
//! attributes and transforms, lights and shaders, geometry.

use super::reader::{Block, Reader, MAX_PRIMITIVES, MAX_SIDE, NO_EFFECT};
use super::syntax::{is_type, points, rotate, Arg};
use super::{Geometry, Light, Projection, ShaderRef, MAX_TRACE_DEPTH};
use crate::linalg::{self, Mat};
use salt_compiler::diag::Code;
use salt_compiler::diag::{Diagnostic, Span};
use salt_compiler::ParamValue;

/// The arguments from the `n`th on (none when there are fewer).
fn tail(args: &[Arg], n: usize) -> &[Arg] {
    args.get(n..).unwrap_or(&[])
}

impl Reader<'_> {
    pub(super) fn request(&mut self, name: &str, span: Span, args: Vec<Arg>) {
        // Inside a frame other than the one read, only frames count.
        if self.skipping > 0 {
            match name {
                "FrameBegin" => self.skipping += 1,
                "FrameEnd" => self.skipping -= 1,
                _ => {}
            }
            return;
        }
        match name {
            // The RIB version line says nothing about the scene.
            "version" => {}
            "FrameBegin" => {
                let number = match args.first() {
                    Some(Arg::Num(n, _)) if n.fract() == 0.0 && n.abs() < 1e15 => *n as i64,
                    _ => self.scene.frames.len() as i64 + 1,
                };
                self.scene.frames.push(number);
                let wanted = !self.frame_taken && self.frame.is_none_or(|f| f == number);
                if !wanted {
                    self.skipping = 1;
                    return;
                }
                self.frame_taken = true;
                self.push(Block::Frame, span)
            }
            "FrameEnd" => self.pop(Block::Frame, span),
            "WorldBegin" => {
                self.world_to_camera = self.ctm;
                self.scene.spaces.insert("world".into(), self.ctm);
                self.push(Block::World, span);
            }
            "WorldEnd" => self.pop(Block::World, span),
            "AttributeBegin" => self.push(Block::Attribute, span),
            "AttributeEnd" => self.pop(Block::Attribute, span),
            "TransformBegin" => self.push(Block::Transform, span),
            "TransformEnd" => self.pop(Block::Transform, span),
            "ObjectBegin" => {
                let Some(handle) = self.handle(name, span, args.first()) else {
                    return;
                };
                self.push(Block::Object, span);
                // A definition is in its own space: instances place it.
                self.ctm = linalg::IDENTITY;
                self.defining = Some(handle);
            }
            "ObjectEnd" => {
                self.pop(Block::Object, span);
                self.defining = None;
            }
            "ObjectInstance" => {
                let Some(handle) = self.handle(name, span, args.first()) else {
                    return;
                };
                match self.definitions.get(&handle).cloned() {
                    Some(parts) if self.primitives + parts.len() > MAX_PRIMITIVES => {
                        self.error(Code::RibLimit,
                            span,
                            format!(
                                "this instance would make the scene more than {MAX_PRIMITIVES} primitives ({} so far, {} in \"{handle}\")",
                                self.primitives,
                                parts.len()
                            ),
                        )
                        .add_note("help: instances of instances multiply; Salt bounds the total so a scene cannot exhaust memory");
                    }
                    Some(parts) => {
                        for (g, m, _) in parts {
                            let saved = self.ctm;
                            self.ctm = linalg::mul(&m, &self.ctm);
                            self.add_geometry(g, span);
                            self.ctm = saved;
                        }
                    }
                    None => {
                        self.error(
                            Code::RibMissing,
                            span,
                            format!("no object \"{handle}\" was defined (ObjectBegin)"),
                        );
                    }
                }
            }
            "Format" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    let (w, h) = (v[0], v[1]);
                    if !(1.0..=MAX_SIDE as f64).contains(&w)
                        || !(1.0..=MAX_SIDE as f64).contains(&h)
                    {
                        self.error(
                            Code::RibLimit,
                            span,
                            format!("Format {w} x {h} is out of range (1..{MAX_SIDE} per side)"),
                        );
                        return;
                    }
                    self.scene.width = w as usize;
                    self.scene.height = h as usize;
                    self.scene.pixel_aspect = if v[2] > 0.0 { v[2] } else { 1.0 };
                }
            }
            "Projection" => {
                let Some(kind) = self.string(name, span, &args) else {
                    return;
                };
                let params = self.params(tail(&args, 1));
                self.scene.projection = match kind.as_str() {
                    "perspective" => Projection::Perspective {
                        fov: params
                            .iter()
                            .find_map(|(n, v)| match (n.as_str(), v) {
                                ("fov", ParamValue::Float(f)) => Some(*f),
                                _ => None,
                            })
                            .unwrap_or(90.0),
                    },
                    "orthographic" => Projection::Orthographic,
                    other => {
                        self.error(
                            Code::RibRequest,
                            args[0].span(),
                            format!("unknown projection \"{other}\""),
                        )
                        .add_note("help: Salt knows \"perspective\" and \"orthographic\"");
                        return;
                    }
                };
            }
            "ScreenWindow" => {
                if let Some(v) = self.numbers(name, span, &args, 4) {
                    self.scene.screen_window = Some([v[0], v[1], v[2], v[3]]);
                }
            }
            "Clipping" => {
                if let Some(v) = self.numbers(name, span, &args, 2) {
                    self.scene.clipping = (v[0], v[1]);
                }
            }
            "PixelSamples" => {
                if let Some(v) = self.numbers(name, span, &args, 2) {
                    self.scene.pixel_samples = (v[0].clamp(1.0, 16.0), v[1].clamp(1.0, 16.0));
                }
            }
            "Exposure" => {
                if let Some(v) = self.numbers(name, span, &args, 2) {
                    self.scene.exposure = (v[0], v[1]);
                }
            }
            "Display" => {
                if let Some(f) = self.string(name, span, &args) {
                    if self.scene.display.is_none() {
                        self.scene.display = Some(f);
                        self.scene.display_span = Some(span);
                    }
                }
            }
            "Identity" => {
                self.ctm = if self.stack.iter().any(|b| b.0 == Block::World) {
                    self.world_to_camera
                } else {
                    linalg::IDENTITY
                }
            }
            "Transform" => {
                if let Some(v) = self.numbers(name, span, &args, 16) {
                    let m: Mat = std::array::from_fn(|i| v[i]);
                    let base = if self.stack.iter().any(|b| b.0 == Block::World) {
                        self.world_to_camera
                    } else {
                        linalg::IDENTITY
                    };
                    self.ctm = linalg::mul(&m, &base);
                }
            }
            "ConcatTransform" => {
                if let Some(v) = self.numbers(name, span, &args, 16) {
                    self.transform(std::array::from_fn(|i| v[i]));
                }
            }
            "Translate" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    self.transform(linalg::translate([v[0], v[1], v[2]]));
                }
            }
            "Scale" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    let mut m = linalg::IDENTITY;
                    m[0] = v[0];
                    m[5] = v[1];
                    m[10] = v[2];
                    self.transform(m);
                }
            }
            "Rotate" => {
                if let Some(v) = self.numbers(name, span, &args, 4) {
                    self.transform(rotate(v[0], [v[1], v[2], v[3]]));
                }
            }
            "CoordinateSystem" => {
                if let Some(n) = self.string(name, span, &args) {
                    self.scene.spaces.insert(n, self.ctm);
                }
            }
            "Declare" => match args.as_slice() {
                [Arg::Str(n, _), Arg::Str(t, _)] => {
                    self.declared.insert(
                        n.clone(),
                        t.split_whitespace()
                            .rfind(|w| is_type(w) || w.contains('['))
                            .unwrap_or(t)
                            .to_string(),
                    );
                }
                _ => {
                    self.error(
                        Code::RibRequest,
                        span,
                        "`Declare` takes a name and a type (two strings)",
                    );
                }
            },
            "LightSource" | "AreaLightSource" => {
                let Some(shader) = self.string(name, span, &args) else {
                    return;
                };
                // An optional handle (number or string) precedes the
                // parameter pairs.
                let rest = tail(&args, 1);
                let (handle, params) = if rest.len() % 2 == 1 {
                    let h = match &rest[0] {
                        Arg::Num(v, _) => v.to_string(),
                        Arg::Str(s, _) => s.clone(),
                        a => {
                            self.error(
                                Code::RibRequest,
                                a.span(),
                                "a light handle is a number or a string",
                            );
                            return;
                        }
                    };
                    (h, self.params(&rest[1..]))
                } else {
                    (self.scene.lights.len().to_string(), self.params(rest))
                };
                let idx = self.scene.lights.len();
                self.scene.lights.push(Light {
                    shader: ShaderRef {
                        name: shader,
                        params,
                        span: args[0].span(),
                        to_camera: self.ctm,
                    },
                    handle,
                });
                self.attrs.lights.push(idx);
            }
            "Illuminate" => {
                let (h, on) = match args.as_slice() {
                    [Arg::Num(h, _), Arg::Num(on, _)] => (h.to_string(), *on != 0.0),
                    [Arg::Str(h, _), Arg::Num(on, _)] => (h.clone(), *on != 0.0),
                    _ => {
                        self.error(
                            Code::RibRequest,
                            span,
                            "`Illuminate` takes a light handle and 0 or 1",
                        );
                        return;
                    }
                };
                match self.scene.lights.iter().position(|l| l.handle == h) {
                    Some(i) => {
                        self.attrs.lights.retain(|x| *x != i);
                        if on {
                            self.attrs.lights.push(i);
                        }
                    }
                    None => {
                        self.error(Code::RibMissing, span, format!("no light with handle {h}"));
                    }
                }
            }
            "Surface" => self.attrs.surface = self.shader(name, span, &args),
            "Displacement" => self.attrs.displacement = self.shader(name, span, &args),
            "Atmosphere" => self.attrs.atmosphere = self.shader(name, span, &args),
            "Imager" => self.scene.imager = self.shader(name, span, &args),
            "Color" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    self.attrs.color = [v[0], v[1], v[2]];
                }
            }
            "Opacity" => {
                if let Some(v) = self.numbers(name, span, &args, 3) {
                    self.attrs.opacity = [v[0], v[1], v[2]];
                }
            }
            "Sides" => {
                if let Some(v) = self.numbers(name, span, &args, 1) {
                    self.attrs.two_sided = v[0] != 1.0;
                }
            }
            "ReverseOrientation" => self.attrs.reversed = !self.attrs.reversed,
            "Orientation" => {
                // "outside" is the handedness of the current coordinate
                // system (RISpec): camera space is left-handed, so "lh"
                // is outside where the transform to camera keeps
                // handedness (a positive determinant), "rh" where it
                // mirrors.
                if let Some(o) = self.string(name, span, &args) {
                    let left_handed = linalg::determinant(&self.ctm) > 0.0;
                    self.attrs.reversed = match o.as_str() {
                        "outside" => false,
                        "inside" => true,
                        "lh" => !left_handed,
                        "rh" => left_handed,
                        other => {
                            self.error(Code::RibRequest,
                                args[0].span(),
                                format!("unknown orientation \"{other}\""),
                            )
                            .add_note("help: RIB's orientations are \"outside\", \"inside\", \"lh\" and \"rh\"");
                            return;
                        }
                    };
                }
            }
            "Option" => {
                let params = self.params(tail(&args, 1));
                if matches!(args.first(), Some(Arg::Str(s, _)) if s == "searchpath") {
                    for (n, v) in params {
                        match (n.as_str(), v) {
                            ("shader", ParamValue::Str(value)) => {
                                let entries = self.search_entries(&n, &value, span);
                                self.scene.shader_paths.extend(entries);
                            }
                            ("texture", ParamValue::Str(value)) => {
                                let entries = self.search_entries(&n, &value, span);
                                self.scene.texture_paths.extend(entries);
                            }
                            ("archive", ParamValue::Str(value)) => {
                                let entries = self.search_entries(&n, &value, span);
                                self.archive_paths.extend(entries);
                            }
                            (other, _) => {
                                self.ignore(&format!("Option \"searchpath\" \"{other}\""), span)
                            }
                        }
                    }
                } else if matches!(args.first(), Some(Arg::Str(s, _)) if s == "user") {
                    self.scene.user_options.extend(params);
                } else if matches!(args.first(), Some(Arg::Str(s, _)) if s == "trace") {
                    for (n, v) in params {
                        match (n.as_str(), v) {
                            ("maxdepth", ParamValue::Float(d)) if d >= 0.0 => {
                                self.scene.trace_max_depth = (d as u32).min(MAX_TRACE_DEPTH)
                            }
                            (other, _) => {
                                self.ignore(&format!("Option \"trace\" \"{other}\""), span)
                            }
                        }
                    }
                } else {
                    self.ignore("Option", span);
                }
            }
            "Attribute" => {
                let Some(category) = self.string(name, span, &args) else {
                    return;
                };
                let params = self.params(tail(&args, 1));
                for (n, v) in params {
                    match (category.as_str(), n.as_str(), v) {
                        ("identifier", "name", ParamValue::Str(id)) => {
                            self.attrs.identifier = Some(id)
                        }
                        ("displacementbound", "sphere", ParamValue::Float(r)) => {
                            self.attrs.displacement_bound = r
                        }
                        ("user", _, v) => self.attrs.user.push((n, v)),
                        ("visibility", "transmission", ParamValue::Float(v)) => {
                            self.attrs.casts_shadows = v != 0.0
                        }
                        ("visibility", "transmission", ParamValue::Str(s)) => {
                            self.attrs.casts_shadows = s != "transparent"
                        }
                        ("visibility", "trace", ParamValue::Float(v)) => {
                            self.attrs.trace_visible = v != 0.0
                        }
                        ("render", "casts_shadows", ParamValue::Str(s)) => {
                            self.attrs.casts_shadows = s != "none"
                        }
                        // Rays meet each object's `Opacity` (PRMan's
                        // "primitive"); shaders are not run at ray hits.
                        ("shade", "transmissionhitmode", ParamValue::Str(_)) => {}
                        (c, n, _) => self.ignore(&format!("Attribute \"{c}\" \"{n}\""), span),
                    }
                }
            }
            "TextureCoordinates" => {
                if let Some(v) = self.numbers(name, span, &args, 8) {
                    self.attrs.texture_coordinates =
                        [[v[0], v[1]], [v[2], v[3]], [v[4], v[5]], [v[6], v[7]]];
                }
            }
            "ShadingRate" => {
                if let Some(v) = self.numbers(name, span, &args, 1) {
                    self.attrs.shading_rate = v[0];
                }
            }
            "FrameAspectRatio" => {
                if let Some(v) = self.numbers(name, span, &args, 1) {
                    self.scene.frame_aspect = Some(v[0]);
                }
            }
            "CropWindow" => {
                if let Some(v) = self.numbers(name, span, &args, 4) {
                    self.scene.crop_window = [v[0], v[1], v[2], v[3]];
                }
            }
            "Shutter" => {
                if let Some(v) = self.numbers(name, span, &args, 2) {
                    self.scene.shutter = [v[0], v[1]];
                }
            }
            "Sphere" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(4)], 4) {
                    self.params(tail(&args, 4));
                    self.add_geometry(
                        Geometry::Sphere {
                            radius: v[0],
                            zmin: v[1],
                            zmax: v[2],
                            thetamax: v[3],
                        },
                        span,
                    );
                }
            }
            "Disk" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(3)], 3) {
                    self.add_geometry(
                        Geometry::Disk {
                            height: v[0],
                            radius: v[1],
                            thetamax: v[2],
                        },
                        span,
                    );
                }
            }
            "Cylinder" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(4)], 4) {
                    self.add_geometry(
                        Geometry::Cylinder {
                            radius: v[0],
                            zmin: v[1],
                            zmax: v[2],
                            thetamax: v[3],
                        },
                        span,
                    );
                }
            }
            "Cone" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(3)], 3) {
                    self.add_geometry(
                        Geometry::Cone {
                            height: v[0],
                            radius: v[1],
                            thetamax: v[2],
                        },
                        span,
                    );
                }
            }
            "Hyperboloid" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(7)], 7) {
                    self.add_geometry(
                        Geometry::Hyperboloid {
                            p1: [v[0], v[1], v[2]],
                            p2: [v[3], v[4], v[5]],
                            thetamax: v[6],
                        },
                        span,
                    );
                }
            }
            "Paraboloid" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(4)], 4) {
                    self.add_geometry(
                        Geometry::Paraboloid {
                            rmax: v[0],
                            zmin: v[1],
                            zmax: v[2],
                            thetamax: v[3],
                        },
                        span,
                    );
                }
            }
            "Torus" => {
                if let Some(v) = self.numbers(name, span, &args[..args.len().min(5)], 5) {
                    self.add_geometry(
                        Geometry::Torus {
                            major: v[0],
                            minor: v[1],
                            phimin: v[2],
                            phimax: v[3],
                            thetamax: v[4],
                        },
                        span,
                    );
                }
            }
            "Basis" => self.basis(name, span, &args),
            "PatchMesh" => self.patch_mesh(name, span, &args),
            "NuPatch" => self.nu_patch(name, span, &args),
            "SubdivisionMesh" => self.subdivision_mesh(name, span, &args),
            "Points" => self.points_request(name, span, &args),
            "Curves" => self.curves_request(name, span, &args),
            "Patch" => {
                let Some(kind) = self.string(name, span, &args) else {
                    return;
                };
                if kind == "bicubic" {
                    self.patch_mesh(name, span, &args);
                    return;
                }
                let params = self.params(tail(&args, 1));
                if kind != "bilinear" {
                    self.error(
                        Code::RibPrimitive,
                        args[0].span(),
                        format!("`Patch`: unknown patch type \"{kind}\""),
                    );
                    return;
                }
                match points(&params, "P") {
                    Some(p) if p.len() == 4 => self.add_geometry(
                        Geometry::Patch {
                            p: [p[0], p[1], p[2], p[3]],
                        },
                        span,
                    ),
                    _ => {
                        self.error(
                            Code::RibPrimitive,
                            span,
                            "a bilinear Patch needs \"P\" with 4 points (12 numbers)",
                        );
                    }
                }
            }
            "Polygon" => {
                let params = self.params(&args);
                match points(&params, "P") {
                    Some(p) if p.len() >= 3 => {
                        let faces = vec![(0..p.len()).collect()];
                        self.mesh(faces, p, &params, span);
                    }
                    _ => {
                        self.error(
                            Code::RibPrimitive,
                            span,
                            "a Polygon needs \"P\" with at least 3 points",
                        );
                    }
                }
            }
            "PointsPolygons" | "PointsGeneralPolygons" => {
                let general = name == "PointsGeneralPolygons";
                let fixed = if general { 3 } else { 2 };
                let arrays: Vec<Vec<f64>> = args
                    .iter()
                    .take(fixed)
                    .map(|a| match a {
                        Arg::Array(v, _) => v
                            .iter()
                            .filter_map(|x| match x {
                                Arg::Num(n, _) => Some(*n),
                                _ => None,
                            })
                            .collect(),
                        Arg::Num(n, _) => vec![*n],
                        _ => Vec::new(),
                    })
                    .collect();
                if arrays.len() < fixed {
                    self.error(
                        Code::RibPrimitive,
                        span,
                        format!("`{name}` needs {fixed} arrays before its parameters"),
                    );
                    return;
                }
                let params = self.params(&args[fixed..]);
                let Some(p) = points(&params, "P") else {
                    self.error(Code::RibPrimitive, span, format!("`{name}` needs \"P\""));
                    return;
                };
                // nloops per polygon (general), then nverts per loop, then
                // indices. Counts are checked against the arrays they index
                // before anything is built, so a huge or negative count is an
                // error, not a long loop. Per polygon: the outer loop's
                // vertices and its holes' (holes are skipped).
                let counts = |what: &str, v: &[f64], this: &mut Self| -> Option<Vec<usize>> {
                    let ok = v.iter().all(|x| *x >= 0.0 && x.fract() == 0.0 && *x <= 1e9);
                    if !ok {
                        this.error(
                            Code::RibPrimitive,
                            span,
                            format!("`{name}`: {what} must be whole numbers from 0 to 10^9"),
                        );
                        return None;
                    }
                    Some(v.iter().map(|x| *x as usize).collect())
                };
                let must_sum = |what: &str, v: &[usize], len: usize, of: &str, this: &mut Self| {
                    let total: usize = v.iter().sum();
                    if total != len {
                        this.error(
                            Code::RibPrimitive,
                            span,
                            format!(
                                "`{name}`: the {what} add up to {total}, but {len} {of} are given"
                            ),
                        );
                        return false;
                    }
                    true
                };
                let (nverts, verts): (Vec<(usize, usize)>, _) = if general {
                    let (Some(nloops), Some(nv)) = (
                        counts("loop counts", &arrays[0], self),
                        counts("vertex counts", &arrays[1], self),
                    ) else {
                        return;
                    };
                    if !must_sum("loop counts", &nloops, nv.len(), "vertex counts", self)
                        || !must_sum(
                            "vertex counts",
                            &nv,
                            arrays[2].len(),
                            "vertex indices",
                            self,
                        )
                    {
                        return;
                    }
                    let mut out = Vec::with_capacity(nloops.len());
                    let mut li = 0;
                    for loops in nloops {
                        if loops == 0 {
                            continue;
                        }
                        let holes: usize = nv[li + 1..li + loops].iter().sum();
                        out.push((nv[li], holes));
                        li += loops;
                    }
                    (out, &arrays[2])
                } else {
                    let Some(nv) = counts("vertex counts", &arrays[0], self) else {
                        return;
                    };
                    if !must_sum(
                        "vertex counts",
                        &nv,
                        arrays[1].len(),
                        "vertex indices",
                        self,
                    ) {
                        return;
                    }
                    (nv.into_iter().map(|n| (n, 0)).collect(), &arrays[1])
                };
                let bad_index = verts
                    .iter()
                    .find(|v| !(**v >= 0.0 && v.fract() == 0.0 && (**v as usize) < p.len()));
                if let Some(v) = bad_index {
                    self.error(
                        Code::RibPrimitive,
                        span,
                        format!(
                            "`{name}`: vertex index {v} is not one of \"P\"'s {} points",
                            p.len()
                        ),
                    );
                    return;
                }
                let mut faces = Vec::with_capacity(nverts.len());
                let mut at = 0usize;
                for (n, holes) in &nverts {
                    faces.push(verts[at..at + n].iter().map(|v| *v as usize).collect());
                    at += n + holes;
                }
                self.mesh(faces, p, &params, span);
            }
            "ReadArchive" => {
                if let Some(archive) = self.string(name, span, &args) {
                    self.read_archive(&archive, args[0].span());
                }
            }
            n if NO_EFFECT.contains(&n) => self.ignore(n, span),
            other => {
                if self.ignored.insert(other.to_string()) {
                    self.diags.push(
                        Diagnostic::warning(
                            Code::RibRequest,
                            span,
                            format!("unknown RIB request `{other}` is ignored"),
                        )
                        .with_label("not a request Salt knows"),
                    );
                }
            }
        }
    }

    pub(super) fn mesh(
        &mut self,
        faces: Vec<Vec<usize>>,
        p: Vec<[f64; 3]>,
        params: &[(String, ParamValue)],
        span: Span,
    ) {
        let n = points(params, "N").filter(|v| v.len() == p.len());
        let st = params.iter().find_map(|(k, v)| match (k.as_str(), v) {
            ("st", ParamValue::Array(a)) if a.len() == 2 * p.len() => {
                Some(a.chunks(2).map(|c| [c[0], c[1]]).collect())
            }
            _ => None,
        });
        let colors = self.vertex_colors(params, p.len(), span);
        self.add_geometry(
            Geometry::Mesh {
                faces,
                p,
                n,
                st,
                colors,
                uv: None,
            },
            span,
        );
    }

    /// A primitive's `"Cs"`/`"Os"` given per vertex (varying or vertex,
    /// `count` of them), or once (constant); another count is a warning
    /// and the object's `Color`/`Opacity` apply.
    pub(super) fn vertex_colors(
        &mut self,
        params: &[(String, ParamValue)],
        count: usize,
        span: Span,
    ) -> Option<super::VertexColors> {
        let channel = |name: &str, this: &mut Self| -> Option<Vec<[f64; 3]>> {
            let values: Vec<f64> = params.iter().find_map(|(k, v)| match (k == name, v) {
                (true, ParamValue::Triple(t)) => Some(t.to_vec()),
                (true, ParamValue::Array(a)) => Some(a.clone()),
                (true, ParamValue::Float(f)) => Some(vec![*f; 3]),
                _ => None,
            })?;
            let triples: Vec<[f64; 3]> =
                values.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
            match triples.len() {
                n if n == count && values.len() == 3 * n => Some(triples),
                1 if values.len() == 3 => Some(vec![triples[0]; count]),
                _ => {
                    this.ignore(
                        &format!("\"{name}\" of {} numbers (Salt reads one colour per vertex, or one for all)", values.len()),
                        span,
                    );
                    None
                }
            }
        };
        let cs = channel("Cs", self);
        let os = channel("Os", self);
        (cs.is_some() || os.is_some()).then_some(super::VertexColors { cs, os })
    }
}
