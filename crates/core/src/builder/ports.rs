//! Typed names of a node's ports, for the node's own code: [`node_ports!`](crate::node_ports)
//! gives each declared kind a view with one field per port (`Self::INPUTS.normal`,
//! `Self::OUTPUTS.color`, `Self::PARAMS.scale`), so a misspelt port is a compile error rather
//! than a misuse `compile()` reports. [`NodeBuilder`](super::NodeBuilder) takes them, or a
//! plain `&str` for names made at run time.

use std::marker::PhantomData;

/// The name of input port of type `T` (a port type of the declaration).
pub struct InPort<T> {
    name: &'static str,
    ty: PhantomData<fn() -> T>,
}

/// The name of an output port of type `T`.
pub struct OutPort<T> {
    name: &'static str,
    ty: PhantomData<fn() -> T>,
}

/// The name of a parameter of kind `K` (a [`ParamKind`](crate::fluent::ParamKind)).
pub struct ParamPort<K> {
    name: &'static str,
    ty: PhantomData<fn() -> K>,
}

macro_rules! port_tokens {
    ($($token:ident),*) => {$(
        impl<T> $token<T> {
            pub const fn new(name: &'static str) -> Self {
                $token { name, ty: PhantomData }
            }
            /// One port per name (per light, from
            /// [`per_light_names!`](crate::per_light_names); per component).
            pub const fn each<const N: usize>(names: [&'static str; N]) -> [Self; N] {
                let mut out = [Self::new(""); N];
                let mut i = 0;
                while i < N {
                    out[i] = Self::new(names[i]);
                    i += 1;
                }
                out
            }
            pub const fn name(&self) -> &'static str {
                self.name
            }
        }
        // Not derived: a derive would ask `T: Clone` of the port type marker.
        impl<T> Clone for $token<T> {
            fn clone(&self) -> Self {
                *self
            }
        }
        impl<T> Copy for $token<T> {}
        impl<T> std::fmt::Debug for $token<T> {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                write!(f, "{}({:?})", stringify!($token), self.name)
            }
        }
    )*};
}
port_tokens!(InPort, OutPort, ParamPort);

/// What names an input (or a texture input) in [`NodeBuilder`](super::NodeBuilder): an
/// [`InPort`] of the node's declaration, or a name made at run time.
pub trait InputName {
    fn input_name(&self) -> &str;
}
/// What names an output: an [`OutPort`] or a run-time name.
pub trait OutputName {
    fn output_name(&self) -> &str;
}
/// What names a parameter: a [`ParamPort`] or a run-time name.
pub trait ParamName {
    fn param_name(&self) -> &str;
}

impl<T> InputName for InPort<T> {
    fn input_name(&self) -> &str {
        self.name
    }
}
impl<T> OutputName for OutPort<T> {
    fn output_name(&self) -> &str {
        self.name
    }
}
impl<K> ParamName for ParamPort<K> {
    fn param_name(&self) -> &str {
        self.name
    }
}

macro_rules! run_time_names {
    ($($t:ty),*) => {$(
        impl InputName for $t {
            fn input_name(&self) -> &str {
                self
            }
        }
        impl OutputName for $t {
            fn output_name(&self) -> &str {
                self
            }
        }
        impl ParamName for $t {
            fn param_name(&self) -> &str {
                self
            }
        }
    )*};
}
run_time_names!(&str, &&str, &String, String);

/// A port's name from the identifier it is declared with: `r#in` declares port `in`.
pub const fn port_name(ident: &'static str) -> &'static str {
    let bytes = ident.as_bytes();
    if bytes.len() > 2 && bytes[0] == b'r' && bytes[1] == b'#' {
        ident.split_at(2).1
    } else {
        ident
    }
}

/// The port type of a port whose type the node's options choose (core's `math`, `swizzle`,
/// ..), for kinds declared with [`node_kind!`](crate::node_kind).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dynamic {}
