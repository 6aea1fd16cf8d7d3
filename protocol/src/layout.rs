//! A `const` description of every payload: field names, wire types, units.
//!
//! The structs in [`crate::types`], [`crate::unit`] and [`crate::sim`] are declared through a
//! macro that emits both the Rust type (encoded by bincode) and this description, so the
//! generated documents (`iadcs.dbc`, `c/iadcs_msgs.h`) and the checks of `SPEC.md` use the
//! same field list as the encoder. Payloads are fixed-size: `SIZE` is known for every type.

use bincode::{Decode, Encode};

/// A primitive wire type (all big-endian).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prim {
    /// Unsigned 8-bit.
    U8,
    /// Signed 8-bit.
    I8,
    /// Unsigned 16-bit.
    U16,
    /// Signed 16-bit.
    I16,
    /// Unsigned 32-bit.
    U32,
    /// Signed 32-bit.
    I32,
    /// Unsigned 64-bit.
    U64,
    /// IEEE 754 binary32.
    F32,
}

impl Prim {
    /// Size in bytes.
    pub const fn size(self) -> usize {
        match self {
            Prim::U8 | Prim::I8 => 1,
            Prim::U16 | Prim::I16 => 2,
            Prim::U32 | Prim::I32 | Prim::F32 => 4,
            Prim::U64 => 8,
        }
    }
    /// Whether the type is signed (floats count as signed).
    pub const fn signed(self) -> bool {
        matches!(self, Prim::I8 | Prim::I16 | Prim::I32 | Prim::F32)
    }
    /// The name used in SPEC.md (`u8`, `i16`, `f32` …).
    pub const fn name(self) -> &'static str {
        match self {
            Prim::U8 => "u8",
            Prim::I8 => "i8",
            Prim::U16 => "u16",
            Prim::I16 => "i16",
            Prim::U32 => "u32",
            Prim::I32 => "i32",
            Prim::U64 => "u64",
            Prim::F32 => "f32",
        }
    }
}

/// What one element of a field is.
#[derive(Debug, Clone, Copy)]
pub enum Shape {
    /// A primitive.
    Prim(Prim),
    /// A `u8` restricted to the listed `(value, name)` pairs.
    Enum(&'static [(u8, &'static str)]),
    /// A nested struct.
    Struct(&'static [Field]),
}

/// A field's type: `count` consecutive elements of `shape` (count 1 = not an array).
#[derive(Debug, Clone, Copy)]
pub struct Ty {
    /// Element shape.
    pub shape: Shape,
    /// Number of elements.
    pub count: usize,
    /// Name of the element type (`SensorTm`, `OperationMode`, `f32` …).
    pub name: &'static str,
    /// One-line description of the element type (empty for primitives).
    pub doc: &'static str,
}

impl Ty {
    /// One primitive.
    pub const fn prim(p: Prim) -> Ty {
        Ty {
            shape: Shape::Prim(p),
            count: 1,
            name: p.name(),
            doc: "",
        }
    }
    /// One nested struct.
    pub const fn structure(name: &'static str, doc: &'static str, fields: &'static [Field]) -> Ty {
        Ty {
            shape: Shape::Struct(fields),
            count: 1,
            name,
            doc,
        }
    }
    /// `n` of this type.
    pub const fn times(self, n: usize) -> Ty {
        Ty {
            shape: self.shape,
            count: self.count * n,
            name: self.name,
            doc: self.doc,
        }
    }
    /// Size of one element in bytes.
    pub const fn elem_size(&self) -> usize {
        match self.shape {
            Shape::Prim(p) => p.size(),
            Shape::Enum(_) => 1,
            Shape::Struct(fields) => fields_size(fields),
        }
    }
    /// Size in bytes.
    pub const fn size(&self) -> usize {
        self.elem_size() * self.count
    }
}

/// Total size of a field list.
pub const fn fields_size(fields: &[Field]) -> usize {
    let mut i = 0;
    let mut n = 0;
    while i < fields.len() {
        n += fields[i].ty.size();
        i += 1;
    }
    n
}

/// One named field of a payload.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// Field name (as in the Rust struct).
    pub name: &'static str,
    /// Wire type.
    pub ty: Ty,
    /// Unit as the iADCS-100 uses it (`uT`, `mdeg/s`, `rpm`, `mA.m2`, `ms` …), empty if none.
    pub unit: &'static str,
    /// One-line description.
    pub doc: &'static str,
}

impl Field {
    /// A field description.
    pub const fn new(name: &'static str, ty: Ty, unit: &'static str, doc: &'static str) -> Field {
        Field {
            name,
            ty,
            unit,
            doc,
        }
    }
}

/// A fixed-size wire payload: bincode-encodable, with a const layout.
pub trait Wire: Encode + Decode<()> + Sized {
    /// The layout.
    const TY: Ty;
    /// Encoded size in bytes.
    const SIZE: usize = Self::TY.size();
}

macro_rules! prim_wire {
    ($($t:ty => $p:ident),*) => { $( impl Wire for $t { const TY: Ty = Ty::prim(Prim::$p); } )* };
}
prim_wire!(u8 => U8, i8 => I8, u16 => U16, i16 => I16, u32 => U32, i32 => I32, u64 => U64, f32 => F32);

impl<T: Wire, const N: usize> Wire for [T; N] {
    const TY: Ty = T::TY.times(N);
}

/// The empty payload (no bytes).
impl Wire for () {
    const TY: Ty = Ty {
        shape: Shape::Prim(Prim::U8),
        count: 0,
        name: "()",
        doc: "",
    };
}

/// Write a deterministic, *valid* sample of `ty` into `out` (defined enum values, finite
/// floats, integers spread over their range); returns the bytes written. `seed` varies the
/// values. Used by tests, fuzz seeds and the C/DBC cross-checks.
pub fn sample(ty: &Ty, seed: u32, out: &mut [u8]) -> usize {
    let mut k = 0u32;
    sample_inner(ty, seed, &mut k, out)
}

fn mix(seed: u32, k: u32) -> u32 {
    // splitmix-style integer hash
    let mut x = seed.wrapping_mul(0x9E37_79B9) ^ k.wrapping_mul(0x85EB_CA6B);
    x ^= x >> 16;
    x = x.wrapping_mul(0x7FEB_352D);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846C_A68B);
    x ^ (x >> 16)
}

fn sample_inner(ty: &Ty, seed: u32, k: &mut u32, out: &mut [u8]) -> usize {
    let mut off = 0;
    for _ in 0..ty.count {
        match ty.shape {
            Shape::Struct(fields) => {
                for f in fields {
                    off += sample_inner(&f.ty, seed, k, &mut out[off..]);
                }
            }
            Shape::Enum(values) => {
                let h = mix(seed, *k);
                *k += 1;
                out[off] = values[h as usize % values.len()].0;
                off += 1;
            }
            Shape::Prim(p) => {
                let h = mix(seed, *k);
                *k += 1;
                let n = p.size();
                match p {
                    // multiples of 1/8 in ±1250: exact in f32, so text round trips are exact
                    Prim::F32 => {
                        let v = ((h % 20001) as f32 - 10000.0) / 8.0;
                        out[off..off + 4].copy_from_slice(&v.to_be_bytes());
                    }
                    Prim::U64 => {
                        let v = (u64::from(h) << 32) | u64::from(mix(seed ^ 0x5555, *k));
                        out[off..off + 8].copy_from_slice(&v.to_be_bytes());
                    }
                    _ => out[off..off + n].copy_from_slice(&h.to_be_bytes()[4 - n..]),
                }
                off += n;
            }
        }
    }
    off
}

/// One step of a leaf's path: a field name and, for array fields, the element index.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Seg {
    /// Field name.
    pub name: &'static str,
    /// Element index if the field is an array.
    pub index: Option<usize>,
}

/// A primitive (or enum) element of a payload, with where it sits.
#[derive(Debug, Clone, Copy)]
pub struct Leaf<'a> {
    /// Path from the payload root, e.g. `wheels[1].speed_rpm`.
    pub path: &'a [Seg],
    /// Byte offset in the payload.
    pub offset: usize,
    /// Wire type (enums are `U8`).
    pub prim: Prim,
    /// Defined values if this is an enum.
    pub values: Option<&'static [(u8, &'static str)]>,
    /// The field this element belongs to (unit, doc).
    pub field: &'a Field,
}

const MAX_DEPTH: usize = 8;

/// Call `f` for every primitive element of `ty`, in wire order. A top-level struct's own
/// name is not part of the paths.
pub fn for_each_leaf(ty: &Ty, f: &mut dyn FnMut(&Leaf<'_>)) {
    let mut path = [Seg {
        name: "",
        index: None,
    }; MAX_DEPTH];
    let mut off = 0;
    if let (Shape::Struct(fields), 1) = (ty.shape, ty.count) {
        for fl in fields {
            walk(fl, &mut path, 0, &mut off, f);
        }
        return;
    }
    let root = Field::new("", *ty, "", "");
    walk(&root, &mut path, 0, &mut off, f);
}

fn walk(
    field: &Field,
    path: &mut [Seg; MAX_DEPTH],
    depth: usize,
    off: &mut usize,
    f: &mut dyn FnMut(&Leaf<'_>),
) {
    if depth >= MAX_DEPTH {
        return;
    }
    for i in 0..field.ty.count {
        path[depth] = Seg {
            name: field.name,
            index: if field.ty.count > 1 { Some(i) } else { None },
        };
        match field.ty.shape {
            Shape::Struct(fields) => {
                for fl in fields {
                    walk(fl, path, depth + 1, off, f);
                }
            }
            Shape::Enum(values) => {
                f(&Leaf {
                    path: &path[..=depth],
                    offset: *off,
                    prim: Prim::U8,
                    values: Some(values),
                    field,
                });
                *off += 1;
            }
            Shape::Prim(p) => {
                f(&Leaf {
                    path: &path[..=depth],
                    offset: *off,
                    prim: p,
                    values: None,
                    field,
                });
                *off += p.size();
            }
        }
    }
}
