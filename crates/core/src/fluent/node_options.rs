//! The option half of a node declaration: the macros [`node_ports!`](crate::node_ports) and
//! [`node_kind!`](crate::node_kind) expand their `kind`, `description` and `options` parts
//! with, and [`declared_node!`](crate::declared_node) for the `Node` impl. What they generate
//! implements the traits of [`crate::declare`].

/// The options of a declaration: [`OptionSet`](crate::declare::OptionSet) for the node itself
/// (`options { .. }`: one field per option) or for a struct it declares (`options as Name`).
#[doc(hidden)]
#[macro_export]
macro_rules! __node_options {
    (vis [$vis:vis] node [$node:ty]) => {};
    (vis [$vis:vis] node [$node:ty] [] { $($entries:tt)* }) => {
        $crate::__node_option_set!($node; $($entries)*);
    };
    (vis [$vis:vis] node [$node:ty] [$optstruct:ident] {
        $( [$($doc:literal)*] $name:ident : $ty:ty [$($default:expr)?] [$($key:ident $val:expr),*]; )*
    }) => {
        #[doc = ::core::concat!("The options of [`", ::core::stringify!($node), "`], as RON writes them.")]
        #[derive(Debug, Clone, PartialEq)]
        $vis struct $optstruct {
            $( $(#[doc = $doc])* pub $name: $ty, )*
        }
        $crate::__node_option_set!($optstruct;
            $( [$($doc)*] $name : $ty [$($default)?] [$($key $val),*]; )*);
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __node_option_set {
    ($target:ty; $( [$($doc:literal)*] $name:ident : $ty:ty [$($default:expr)?] [$($key:ident $val:expr),*]; )*) => {
        impl $crate::declare::OptionSet for $target {
            fn option_specs() -> ::std::vec::Vec<$crate::declare::OptionSpec> {
                ::std::vec![$({
                    let rule = $crate::__option_rule!($ty; [$($default)?] $($key $val),*);
                    $crate::declare::OptionSpec {
                        key: $crate::__option_key!($name; $($key $val),*),
                        doc: $crate::declare::doc_line(&[$($doc),*]),
                        values: <$ty as $crate::declare::OptionKind>::values(&rule),
                        default: $crate::declare::show_default(&rule),
                    }
                }),*]
            }
            fn read_options(
                o: &$crate::Options,
            ) -> ::core::result::Result<Self, $crate::OptionError> {
                o.expect_only(&[$($crate::__option_key!($name; $($key $val),*)),*])?;
                ::core::result::Result::Ok(Self {$(
                    $name: <$ty as $crate::declare::OptionKind>::read(
                        o,
                        $crate::__option_key!($name; $($key $val),*),
                        &$crate::__option_rule!($ty; [$($default)?] $($key $val),*),
                    )?,
                )*})
            }
            #[allow(unused_mut)]
            fn write_options(&self) -> $crate::Options {
                let mut o = $crate::Options::new();
                $(
                    if let ::core::option::Option::Some(v) = $crate::declare::OptionKind::write(
                        &self.$name,
                        &$crate::__option_rule!($ty; [$($default)?] $($key $val),*),
                    ) {
                        o = o.with($crate::__option_key!($name; $($key $val),*), v);
                    }
                )*
                o
            }
        }
    };
}

/// [`DeclaredNode`](crate::declare::DeclaredNode) of a declaration with `kind`.
#[doc(hidden)]
#[macro_export]
macro_rules! __node_declared {
    (node [$node:ty] kind [] ports [$ports:expr] options [$($options:tt)*]) => {};
    (node [$node:ty] kind [$($kind:tt)+] ports [$ports:expr] options []) => {
        ::core::compile_error!("a declaration with `kind` needs `options` (`options {}` for none)");
    };
    (node [$node:ty] kind [$kind:expr; $summary:expr; [$($check:expr)?]]
     ports [$ports:expr] options [[]]) => {
        impl $crate::declare::DeclaredNode for $node {
            const KIND: &'static str = $kind;
            const SUMMARY: &'static str = $summary;
            fn from_options(
                o: &$crate::Options,
            ) -> ::core::result::Result<Self, $crate::OptionError> {
                let node = <Self as $crate::declare::OptionSet>::read_options(o)?;
                $( ($check)(&node)?; )?
                ::core::result::Result::Ok(node)
            }
            fn to_options(&self) -> $crate::Options {
                <Self as $crate::declare::OptionSet>::write_options(self)
            }
            fn option_specs() -> ::std::vec::Vec<$crate::declare::OptionSpec> {
                <Self as $crate::declare::OptionSet>::option_specs()
            }
            fn port_docs() -> ::std::vec::Vec<$crate::declare::PortDoc> {
                $ports
            }
        }
    };
    (node [$node:ty] kind [$kind:expr; $summary:expr; []]
     ports [$ports:expr] options [[$optstruct:ident]]) => {
        impl $crate::declare::DeclaredNode for $node {
            const KIND: &'static str = $kind;
            const SUMMARY: &'static str = $summary;
            fn from_options(
                o: &$crate::Options,
            ) -> ::core::result::Result<Self, $crate::OptionError> {
                let options = <$optstruct as $crate::declare::OptionSet>::read_options(o)?;
                <Self as ::core::convert::TryFrom<$optstruct>>::try_from(options)
            }
            fn to_options(&self) -> $crate::Options {
                $crate::declare::OptionSet::write_options(&$optstruct::from(self))
            }
            fn option_specs() -> ::std::vec::Vec<$crate::declare::OptionSpec> {
                <$optstruct as $crate::declare::OptionSet>::option_specs()
            }
            fn port_docs() -> ::std::vec::Vec<$crate::declare::PortDoc> {
                $ports
            }
        }
    };
}

/// Inside `impl Node for X`, the methods a declaration answers: `kind` and `options`, and
/// with `signature` also the signature of [`node_ports!`](crate::node_ports).
#[macro_export]
macro_rules! declared_node {
    () => {
        fn kind(&self) -> &str {
            <Self as $crate::declare::DeclaredNode>::KIND
        }
        fn options(&self) -> $crate::Options {
            $crate::declare::DeclaredNode::to_options(self)
        }
    };
    (signature) => {
        $crate::declared_node!();
        fn signature(&self) -> $crate::Signature {
            $crate::fluent::TypedNode::declared_signature(self)
        }
    };
}

/// Declares a node kind whose ports follow its options too closely for
/// [`node_ports!`](crate::node_ports) (core's `math`, `swizzle`, ..): its name, description
/// and options as `node_ports!` declares them, and `ports: expr;` the
/// [`PortDoc`](crate::declare::PortDoc)s the description lists (e.g.
/// [`port_docs_of`](crate::declare::port_docs_of) a typical instance's signature).
///
/// ```
/// use shadeloom_core::declare::{DeclaredNode, port_docs_of};
/// use shadeloom_core::{Node, NodeBuilder, OutputSpec, Signature, ValueType};
///
/// #[derive(Debug, Clone)]
/// pub struct Constant {
///     pub ty: ValueType,
/// }
/// shadeloom_core::node_kind! {
///     Constant {
///         kind: "constant";
///         description: "Zero of a type.";
///         ports: port_docs_of(&Constant { ty: ValueType::F32 }.signature());
///         options {
///             ty: ValueType = ValueType::F32, key "type", allowed &[ValueType::F32, ValueType::Vec3];
///         }
///     }
/// }
/// impl Node for Constant {
///     shadeloom_core::declared_node!();
///     fn signature(&self) -> Signature {
///         Signature { outputs: vec![OutputSpec::new("out", self.ty)], ..Default::default() }
///     }
///     fn emit(&self, b: &mut NodeBuilder<'_>) {
///         let zero = shadeloom_core::Value::zero(self.ty).unwrap();
///         b.output("out", shadeloom_core::Expr::constant(zero));
///     }
/// }
/// let node = Constant::from_options(&shadeloom_core::Options::new().with("type", "vec3")).unwrap();
/// assert_eq!(node.ty, ValueType::Vec3);
/// assert!(Constant::from_options(&shadeloom_core::Options::new().with("type", "vec2")).is_err());
/// assert!(Constant::describe().contains("`type` f32|vec3 (default f32)"));
/// ```
#[macro_export]
macro_rules! node_kind {
    (
        $node:ident {
            kind: $kind:expr;
            description: $summary:expr;
            $(check: $check:expr;)?
            ports: $ports:expr;
            options $(as $optstruct:ident)? {
                $( $(#[doc = $optdoc:literal])* $optname:ident : $optty:ty $(= $optdefault:expr)? $(, $optkey:ident $optval:expr)* ; )*
            }
        }
    ) => {
        $crate::__node_options! {
            vis [pub] node [$node]
            [$($optstruct)?] {
                $( [$($optdoc)*] $optname : $optty [$($optdefault)?] [$($optkey $optval),*]; )*
            }
        }
        $crate::__node_declared! {
            node [$node]
            kind [$kind; $summary; [$($check)?]]
            ports [$ports]
            options [[$($optstruct)?]]
        }
    };
}

/// The RON key of an option: its name, or the declaration's `key "..."`.
#[doc(hidden)]
#[macro_export]
macro_rules! __option_key {
    ($name:ident;) => {
        ::core::stringify!($name)
    };
    ($name:ident; key $v:expr $(, $k:ident $w:expr)*) => {
        $v
    };
    ($name:ident; $other:ident $v:expr $(, $k:ident $w:expr)*) => {
        $crate::__option_key!($name; $($k $w),*)
    };
}

/// The [`OptionRule`](crate::declare::OptionRule) of an option from its default and keys.
#[doc(hidden)]
#[macro_export]
macro_rules! __option_rule {
    ($ty:ty; [$($default:expr)?] $($key:ident $val:expr),*) => {{
        #[allow(unused_mut)]
        let mut rule = $crate::declare::OptionRule::<$ty>::default();
        $( rule.default = ::core::option::Option::Some($default); )?
        $( $crate::__option_rule_key!(rule, $key $val); )*
        rule
    }};
}

#[doc(hidden)]
#[macro_export]
macro_rules! __option_rule_key {
    ($rule:ident, key $v:expr) => {};
    ($rule:ident, allowed $v:expr) => {
        $rule.allowed = ::core::option::Option::Some($v);
    };
    ($rule:ident, range $v:expr) => {
        $rule.range = ::core::option::Option::Some($v);
    };
    ($rule:ident, what $v:expr) => {
        $rule.what = $v;
    };
    ($rule:ident, names $v:expr) => {
        $rule.names = ::core::option::Option::Some($v);
    };
}
