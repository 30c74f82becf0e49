//! Checks a deserialized FMU state before it is used: every number finite, every dynamic
//! matrix's dimensions consistent with its data. It walks the value with serde (the same
//! description the state was decoded by), so every field of every model is covered.
//!
//! nalgebra serializes a dynamic matrix as the tuple `(data, nrows, ncols)` (a fixed dimension
//! as `()`), and its own check of `nrows · ncols == data.len()` wraps around on 64 bits: 2³² × 2³²
//! with no data passes it, and the first product then reads memory that is not there.

use serde::ser::{self, Serialize};
use std::fmt;

/// Why a state was refused, with the path of the field (`model.solver.s.q`).
#[derive(Debug)]
pub struct Refusal(pub String);

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Refusal {}

impl ser::Error for Refusal {
    fn custom<T: fmt::Display>(msg: T) -> Self {
        Refusal(msg.to_string())
    }
}

/// Checks `value` (see the module documentation); `what` names it in the message. Returns the
/// length of every sequence in it, in order: its shape, to compare with a model built afresh.
pub fn check<T: Serialize>(value: &T, what: &'static str) -> Result<Vec<usize>, Refusal> {
    let mut probe = Probe {
        path: vec![what],
        lengths: Vec::new(),
    };
    value.serialize(&mut probe)?;
    Ok(probe.lengths)
}

struct Probe {
    path: Vec<&'static str>,
    lengths: Vec<usize>,
}

impl Probe {
    fn refuse(&self, why: impl fmt::Display) -> Refusal {
        Refusal(format!("{}: {why}", self.path.join(".")))
    }

    fn field<T: Serialize + ?Sized>(&mut self, name: &'static str, v: &T) -> Result<(), Refusal> {
        self.path.push(name);
        let result = v.serialize(&mut *self).map(|_| ());
        self.path.pop();
        result
    }
}

/// What a value was, as far as the matrix check needs to know.
#[derive(Clone, Copy, PartialEq)]
enum Leaf {
    Seq(usize),
    Int(u64),
    Unit,
    Other,
}

/// One sequence, tuple, map or struct being walked.
struct Compound<'a> {
    probe: &'a mut Probe,
    leaves: Vec<Leaf>,
}

impl Compound<'_> {
    fn element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Refusal> {
        let leaf = v.serialize(&mut *self.probe)?;
        if self.leaves.len() < 3 {
            self.leaves.push(leaf);
        }
        Ok(())
    }

    /// A `(data, nrows, ncols)` triple must have exactly `nrows · ncols` elements.
    fn end_tuple(self) -> Result<Leaf, Refusal> {
        let dim = |l: Leaf| match l {
            Leaf::Int(n) => Some(n),
            Leaf::Unit => Some(1),
            _ => None,
        };
        if let [Leaf::Seq(len), r, c] = self.leaves[..] {
            if let (Some(r), Some(c)) = (dim(r), dim(c)) {
                if r.checked_mul(c) != Some(len as u64) {
                    return Err(self
                        .probe
                        .refuse(format!("a {r} x {c} matrix with {len} elements")));
                }
            }
        }
        Ok(Leaf::Other)
    }
}

/// Serializer methods for values that carry neither a length nor a float.
macro_rules! leaves_of_no_interest {
    ($($name:ident: $ty:ty),* $(,)?) => {
        $(fn $name(self, _: $ty) -> Result<Leaf, Refusal> {
            Ok(Leaf::Other)
        })*
    };
}

impl<'a> ser::Serializer for &'a mut Probe {
    type Ok = Leaf;
    type Error = Refusal;
    type SerializeSeq = Compound<'a>;
    type SerializeTuple = Compound<'a>;
    type SerializeTupleStruct = Compound<'a>;
    type SerializeTupleVariant = Compound<'a>;
    type SerializeMap = Compound<'a>;
    type SerializeStruct = Compound<'a>;
    type SerializeStructVariant = Compound<'a>;

    fn serialize_f64(self, v: f64) -> Result<Leaf, Refusal> {
        if v.is_finite() {
            Ok(Leaf::Other)
        } else {
            Err(self.refuse(format!("{v} is not a finite number")))
        }
    }
    fn serialize_f32(self, v: f32) -> Result<Leaf, Refusal> {
        self.serialize_f64(v.into())
    }
    fn serialize_u64(self, v: u64) -> Result<Leaf, Refusal> {
        Ok(Leaf::Int(v))
    }
    fn serialize_u32(self, v: u32) -> Result<Leaf, Refusal> {
        Ok(Leaf::Int(v.into()))
    }
    fn serialize_u16(self, v: u16) -> Result<Leaf, Refusal> {
        Ok(Leaf::Int(v.into()))
    }
    fn serialize_u8(self, v: u8) -> Result<Leaf, Refusal> {
        Ok(Leaf::Int(v.into()))
    }
    leaves_of_no_interest!(
        serialize_i64: i64,
        serialize_i32: i32,
        serialize_i16: i16,
        serialize_i8: i8,
        serialize_bool: bool,
        serialize_char: char,
        serialize_str: &str,
        serialize_bytes: &[u8],
    );
    fn serialize_none(self) -> Result<Leaf, Refusal> {
        Ok(Leaf::Other)
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<Leaf, Refusal> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<Leaf, Refusal> {
        Ok(Leaf::Unit)
    }
    fn serialize_unit_struct(self, _: &'static str) -> Result<Leaf, Refusal> {
        Ok(Leaf::Unit)
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<Leaf, Refusal> {
        Ok(Leaf::Other)
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<Leaf, Refusal> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<Leaf, Refusal> {
        self.field(variant, v).map(|()| Leaf::Other)
    }
    fn serialize_seq(self, len: Option<usize>) -> Result<Compound<'a>, Refusal> {
        let len = len.ok_or_else(|| self.refuse("a sequence of unknown length"))?;
        self.lengths.push(len);
        Ok(Compound {
            probe: self,
            leaves: vec![Leaf::Seq(len)],
        })
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound<'a>, Refusal> {
        Ok(Compound {
            probe: self,
            leaves: Vec::new(),
        })
    }
    fn serialize_tuple_struct(self, _: &'static str, n: usize) -> Result<Compound<'a>, Refusal> {
        self.serialize_tuple(n)
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        n: usize,
    ) -> Result<Compound<'a>, Refusal> {
        self.serialize_tuple(n)
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound<'a>, Refusal> {
        self.serialize_tuple(0)
    }
    fn serialize_struct(self, _: &'static str, n: usize) -> Result<Compound<'a>, Refusal> {
        self.serialize_tuple(n)
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
        n: usize,
    ) -> Result<Compound<'a>, Refusal> {
        self.serialize_tuple(n)
    }
    fn collect_str<T: fmt::Display + ?Sized>(self, _: &T) -> Result<Leaf, Refusal> {
        Ok(Leaf::Other)
    }
}

/// A sequence's elements are checked; its leaf is its length, for the matrix triple around it.
impl ser::SerializeSeq for Compound<'_> {
    type Ok = Leaf;
    type Error = Refusal;
    fn serialize_element<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Refusal> {
        v.serialize(&mut *self.probe).map(|_| ())
    }
    fn end(self) -> Result<Leaf, Refusal> {
        Ok(self.leaves[0])
    }
}

macro_rules! tuple_like {
    ($($trait:ident :: $method:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = Leaf;
            type Error = Refusal;
            fn $method<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Refusal> {
                self.element(v)
            }
            fn end(self) -> Result<Leaf, Refusal> {
                self.end_tuple()
            }
        }
    )*};
}
tuple_like!(
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

impl ser::SerializeMap for Compound<'_> {
    type Ok = Leaf;
    type Error = Refusal;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, k: &T) -> Result<(), Refusal> {
        k.serialize(&mut *self.probe).map(|_| ())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), Refusal> {
        v.serialize(&mut *self.probe).map(|_| ())
    }
    fn end(self) -> Result<Leaf, Refusal> {
        Ok(Leaf::Other)
    }
}

macro_rules! struct_like {
    ($($trait:ident),*) => {$(
        impl ser::$trait for Compound<'_> {
            type Ok = Leaf;
            type Error = Refusal;
            fn serialize_field<T: Serialize + ?Sized>(
                &mut self,
                name: &'static str,
                v: &T,
            ) -> Result<(), Refusal> {
                self.probe.field(name, v)
            }
            fn end(self) -> Result<Leaf, Refusal> {
                Ok(Leaf::Other)
            }
        }
    )*};
}
struct_like!(SerializeStruct, SerializeStructVariant);

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    #[derive(serde::Serialize)]
    struct Sample {
        m: DMatrix<f64>,
        v: DVector<f64>,
        x: f64,
    }

    fn sample() -> Sample {
        Sample {
            m: DMatrix::from_element(3, 2, 1.0),
            v: DVector::from_element(4, 2.0),
            x: 0.5,
        }
    }

    #[test]
    fn a_consistent_finite_value_passes() {
        check(&sample(), "s").unwrap();
    }

    #[test]
    fn a_non_finite_number_is_refused_with_its_path() {
        let mut s = sample();
        s.v[2] = f64::NAN;
        let e = check(&s, "s").unwrap_err().to_string();
        assert!(e.starts_with("s.v: NaN"), "{e}");
        let mut s = sample();
        s.x = f64::INFINITY;
        assert!(check(&s, "s")
            .unwrap_err()
            .to_string()
            .starts_with("s.x: inf"));
    }

    /// The 2³² × 2³² matrix with no data that nalgebra's own check lets through (in a release
    /// build; a debug build panics on the overflow): the triple as nalgebra writes it.
    #[test]
    fn matrix_dimensions_that_do_not_match_the_data_are_refused() {
        let triple = (Vec::<f64>::new(), 1u64 << 32, 1u64 << 32);
        let e = check(&triple, "m").unwrap_err().to_string();
        assert!(
            e.contains("4294967296 x 4294967296 matrix with 0 elements"),
            "{e}"
        );
        assert!(check(&(vec![1.0; 3], 3u64, ()), "v").is_ok());
        assert!(check(&(vec![1.0; 3], 4u64, ()), "v").is_err());
    }
}
