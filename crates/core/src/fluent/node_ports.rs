/// Declares a node kind once: its ports (with types and defaults), its options (each with its
/// type, default and, for an enum, its name table from [`option_enum!`](crate::option_enum)),
/// its name and description. From the declaration come [`TypedNode`](crate::fluent::TypedNode) (the [`Signature`](crate::Signature) in
/// declaration order, and the typed port names the node's code reads: `Self::INPUTS.color`,
/// `Self::OUTPUTS.color`, `Self::PARAMS.amount`, so a misspelt port does not compile), a typed
/// handle struct (a method per input and parameter, a field per output), and with `kind`
/// [`DeclaredNode`](crate::declare::DeclaredNode): `from_options` with the unknown-key
/// check, the option round trip, and the registry description
/// ([`Registry::register_declared`](crate::Registry::register_declared)).
/// [`declared_node!`](crate::declared_node) writes `kind`, `options` and `signature` of the
/// `Node` impl.
///
/// ```
/// use shadeloom_core::declare::DeclaredNode;
/// use shadeloom_core::fluent::{MaterialBuilder, TypedNode, Vec3};
/// use shadeloom_core::{Builtin, Node, NodeBuilder, Options, Registry};
///
/// shadeloom_core::option_enum! {
///     /// Where the color goes.
///     pub enum Towards {
///         White = "white",
///         Black = "black",
///     }
/// }
///
/// /// Brightens (or darkens) a color by `amount`.
/// #[derive(Debug, Clone, Copy)]
/// pub struct Brighten {
///     pub towards: Towards,
///     pub with_mask: bool,
/// }
///
/// shadeloom_core::node_ports! {
///     /// The typed handle of [`Brighten`].
///     pub struct BrightenNode for Brighten as |node| {
///         kind: "brighten";
///         description: "Moves a color towards white or black.";
///         options {
///             towards: Towards = Towards::White;
///             /// Read input `mask`.
///             with_mask: bool = false;
///         }
///         inputs {
///             /// The color to brighten.
///             color: Vec3;
///             /// Where to brighten (only with `with_mask`).
///             mask: f32 = 1.0, when node.with_mask;
///         }
///         outputs {
///             color: Vec3;
///         }
///         params {
///             amount: f32 = 0.25;
///         }
///     }
/// }
///
/// impl Node for Brighten {
///     shadeloom_core::declared_node!(signature);
///     fn emit(&self, b: &mut NodeBuilder<'_>) {
///         let (c, a) = (b.input(Self::INPUTS.color), b.param(Self::PARAMS.amount));
///         let end = match self.towards {
///             Towards::White => shadeloom_core::Expr::vec3(1.0, 1.0, 1.0),
///             Towards::Black => shadeloom_core::Expr::vec3(0.0, 0.0, 0.0),
///         };
///         b.output(Self::OUTPUTS.color, c.mix(&end, &a));
///     }
/// }
///
/// let node = Brighten::from_options(&Options::new().with("towards", "black")).unwrap();
/// assert_eq!(node.to_options(), Options::new().with("towards", "black").with("with_mask", false));
/// assert!(Brighten::from_options(&Options::new().with("toward", "black")).is_err());
/// let mut registry = Registry::new();
/// registry.register_declared::<Brighten>();
/// let (_, doc) = registry.kinds().next().unwrap();
/// assert!(doc.unwrap().contains("`towards` white|black (default white)"));
///
/// let m = MaterialBuilder::new("bright");
/// let lit = m.node(node).color(m.uniform([0.2, 0.3, 0.4])).amount(0.5);
/// m.color(lit.color);
/// let graph = m.finish().unwrap();
/// shadeloom_core::compile(&graph, &Default::default()).unwrap();
/// ```
///
/// The head, each part optional but in this order: `kind: expr; description: expr; [check:
/// expr;]` (the registry name, what the kind does, and a `fn(&Node) -> Result<(),
/// OptionError>` run after the options are read), then `options [as Name] { name: Type [=
/// default] [, key value]; ... }`. Without `as` each option is the node's field of that name;
/// with `as Name` the declaration makes struct `Name` with one field per option and the node
/// provides `TryFrom<Name>` (error [`OptionError`](crate::OptionError)) and `From<&Node> for
/// Name` (the route for nodes whose fields are not their options). Option types: see
/// [`OptionKind`](crate::declare::OptionKind); no default = required (`Option<T>`: absent is
/// `None`). Keys: `key "ron_name"` (e.g. `"type"`), `allowed SLICE` (a subset of the name
/// table), `range a..=b` (integers), `what "..."` (what a required text holds), `names SLICE`
/// (`(bool, name)` pairs for a `bool` spelt as a choice). A kind whose ports follow its options
/// too closely for `inputs` etc. is declared with [`node_kind!`](crate::node_kind) instead.
///
/// The ports, each part optional but in this order: `inputs { name: Type [= default] [, when
/// condition] [, ty value_type]; ... }` (Type: `f32`, `Vec2`, `Vec3`, `Vec4`, `Mat3`,
/// `Texture2d`, `TextureCube`, or a port type of the node's crate that some wires
/// [`Feed`](crate::fluent::Feed); no default = required; default: a [`Builtin`](crate::Builtin), a [`Value`](crate::Value), an `f32` or an
/// [`InputDefault`](crate::InputDefault), see [`IntoDefault`](crate::fluent::IntoDefault); `ty` sets a [`ValueType`](crate::ValueType) that depends on the
/// options, e.g. a cube or 2D map); `outputs { name: Type [, when condition]; ... }` (Type
/// may be [`UnitVec3`](crate::fluent::UnitVec3)); `params { name: Kind = default [, domain expr] [,
/// scene feed] [, when condition]; ... }` (feed: a [`SceneFeed`](crate::SceneFeed)) (Kind: see [`ParamKind`](crate::fluent::ParamKind)); then `resources: expr;` and `builtins:
/// expr;` (`Vec`s, as in [`Signature`](crate::Signature)). Conditions, defaults and types may read the node
/// through the name given after `as |...|`. A port whose condition is false is not in the
/// signature; its handle method and its typed name remain and the linker reports its use with
/// the node's id. Handle methods `named`, `with` and `slot` are reserved. A port named after a
/// keyword is declared raw (`r#in: Vec3;` is port `in`).
///
/// Ports per light: after `inputs`, `per_light_inputs(i < count) { name: Type [= default]
/// [, key value]; ... }`, and after `outputs`, `per_light_outputs(i < count) { name: Type
/// [, when condition]; ... }`. For each light index `i` (a `u8`, which defaults may read, e.g.
/// `Builtin::LightDir(i)`) below `count` (at most [`MAX_LIGHTS`](crate::signature::MAX_LIGHTS))
/// each entry in turn adds port `name{i}` ([`per_light_names!`](crate::per_light_names)):
/// `light0, light_color0, light1, light_color1, ..`. The handle connects an input with
/// `.name(i, source)` (an index past `count` names a port the linker reports) and holds an
/// output in the field `name[i]`, one wire per index up to `MAX_LIGHTS`; the node's code reads
/// `Self::INPUTS.name[i]` and writes `Self::OUTPUTS.name[i]`.
///
/// ```
/// use shadeloom_core::fluent::{MaterialBuilder, TypedNode, Vec3};
/// use shadeloom_core::{Builtin, Node, NodeBuilder, Signature};
///
/// /// Sums the first `lights` light colors.
/// #[derive(Debug, Clone, Copy)]
/// pub struct LightSum {
///     pub lights: u8,
/// }
///
/// shadeloom_core::node_ports! {
///     pub struct LightSumNode for LightSum as |node| {
///         per_light_inputs(i < node.lights) {
///             light_color: Vec3 = Builtin::LightColor(i);
///         }
///         outputs {
///             sum: Vec3;
///         }
///     }
/// }
///
/// impl Node for LightSum {
///     fn kind(&self) -> &str { "light-sum" }
///     fn signature(&self) -> Signature { self.declared_signature() }
///     fn emit(&self, b: &mut NodeBuilder<'_>) {
///         let colors = Self::INPUTS.light_color;
///         let mut sum = b.input(colors[0]);
///         for color in &colors[1..usize::from(self.lights)] {
///             sum = sum + b.input(*color);
///         }
///         b.output(Self::OUTPUTS.sum, sum);
///     }
/// }
///
/// let names: Vec<_> = LightSum { lights: 2 }.declared_signature().inputs.iter().map(|i| i.name).collect();
/// assert_eq!(names, ["light_color0", "light_color1"]);
/// let m = MaterialBuilder::new("sum");
/// let sum = m.node(LightSum { lights: 2 }).light_color(1, m.uniform([0.5, 0.5, 0.5]));
/// m.color(sum.sum);
/// shadeloom_core::compile(&m.finish().unwrap(), &Default::default()).unwrap();
/// ```
#[macro_export]
macro_rules! node_ports {
    (
        $(#[$meta:meta])*
        $vis:vis struct $handle:ident for $node:ty as |$this:ident| {
            $(kind: $kind:expr;
            description: $summary:expr;
            $(check: $check:expr;)?)?
            $(options $(as $optstruct:ident)? {
                $( $(#[doc = $optdoc:literal])* $optname:ident : $optty:ty $(= $optdefault:expr)? $(, $optkey:ident $optval:expr)* ; )*
            })?
            $(inputs {
                $( $(#[doc = $idoc:literal])* $iname:ident : $ity:ty $(= $idefault:expr)? $(, $ikey:ident $ival:expr)* ; )*
            })?
            $(per_light_inputs($liindex:ident < $licount:expr) {
                $( $(#[doc = $lidoc:literal])* $liname:ident : $lity:ty $(= $lidefault:expr)? $(, $likey:ident $lival:expr)* ; )*
            })?
            $(outputs {
                $( $(#[doc = $odoc:literal])* $oname:ident : $oty:ty $(, $okey:ident $oval:expr)* ; )*
            })?
            $(per_light_outputs($loindex:ident < $locount:expr) {
                $( $(#[doc = $lodoc:literal])* $loname:ident : $loty:ty $(, $lokey:ident $loval:expr)* ; )*
            })?
            $(params {
                $( $(#[doc = $pdoc:literal])* $pname:ident : $pty:ty = $pdefault:expr $(, $pkey:ident $pval:expr)* ; )*
            })?
            $(resources: $resources:expr;)?
            $(builtins: $builtins:expr;)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone)]
        $vis struct $handle<'m> {
            slot: $crate::fluent::NodeSlot<'m, $node>,
            $($(
                $(#[doc = $odoc])*
                pub $oname: $crate::fluent::Wire<'m, <$oty as $crate::fluent::PortType>::Value>,
            )*)?
            $($(
                $(#[doc = $lodoc])*
                #[doc = ::core::concat!(
                    "Outputs `", ::core::stringify!($loname), "0`.. by light index."
                )]
                pub $loname: [
                    $crate::fluent::Wire<'m, <$loty as $crate::fluent::PortType>::Value>;
                    $crate::signature::MAX_LIGHTS as usize
                ],
            )*)?
        }

        $crate::__node_options! {
            vis [$vis] node [$node]
            $([$($optstruct)?] {
                $( [$($optdoc)*] $optname : $optty [$($optdefault)?] [$($optkey $optval),*]; )*
            })?
        }

        $crate::__node_declared! {
            node [$node]
            kind [$($kind; $summary; [$($check)?])?]
            ports [<$node as $crate::fluent::TypedNode>::port_docs()]
            options [$([$($optstruct)?])?]
        }

        // The typed port names live in an unnamed scope: they are reached only as
        // `<Node as TypedNode>::INPUTS` (`Self::INPUTS` in the node's code).
        const _: () = {
            $crate::__port_view!(Inputs, InPort,
                [$($( $iname: $ity ),*)?], [$($( $liname: $lity ),*)?]);
            $crate::__port_view!(Outputs, OutPort,
                [$($( $oname: $oty ),*)?], [$($( $loname: $loty ),*)?]);
            $crate::__port_view!(Params, ParamPort, [$($( $pname: $pty ),*)?], []);

            impl $crate::fluent::TypedNode for $node {
                type Handle<'m> = $handle<'m>;
                type Inputs = Inputs;
                type Outputs = Outputs;
                type Params = Params;
                const INPUTS: Inputs = Inputs::NAMES;
                const OUTPUTS: Outputs = Outputs::NAMES;
                const PARAMS: Params = Params::NAMES;

                #[allow(unused_mut, unused_variables, clippy::vec_init_then_push)]
                fn declared_signature(&self) -> $crate::Signature {
                    let $this = self;
                    let mut inputs = ::std::vec::Vec::new();
                    $($(
                        $crate::__fluent_push!(inputs, $crate::InputSpec {
                            name: $crate::builder::port_name(::core::stringify!($iname)),
                            ty: <$ity as $crate::fluent::PortType>::TYPE,
                            default: $crate::__fluent_default!($($idefault)?),
                        }, true $(, $ikey $ival)*);
                    )*)?
                    $($crate::__fluent_per_light!(inputs, $liindex < $licount, $([$crate::InputSpec {
                        name: $crate::per_light_names!($liname)[usize::from($liindex)],
                        ty: <$lity as $crate::fluent::PortType>::TYPE,
                        default: $crate::__fluent_default!($($lidefault)?),
                    }] $($likey $lival),*;)*);)?
                    let mut outputs = ::std::vec::Vec::new();
                    $($(
                        $crate::__fluent_push!(outputs, $crate::OutputSpec {
                            name: $crate::builder::port_name(::core::stringify!($oname)),
                            ty: <$oty as $crate::fluent::PortType>::TYPE,
                            unit: <$oty as $crate::fluent::PortType>::UNIT,
                        }, true $(, $okey $oval)*);
                    )*)?
                    $($crate::__fluent_per_light!(outputs, $loindex < $locount, $([$crate::OutputSpec {
                        name: $crate::per_light_names!($loname)[usize::from($loindex)],
                        ty: <$loty as $crate::fluent::PortType>::TYPE,
                        unit: <$loty as $crate::fluent::PortType>::UNIT,
                    }] $($lokey $loval),*;)*);)?
                    let mut params = ::std::vec::Vec::new();
                    $($(
                        let default = $crate::ParamValue::from($pdefault);
                        $crate::__fluent_push!(params, $crate::ParamSpec {
                            name: $crate::builder::port_name(::core::stringify!($pname)),
                            ty: <$pty as $crate::fluent::ParamKind>::param_type(&default),
                            default,
                            domain: $crate::ParamDomain::Any,
                            scene: ::core::option::Option::None,
                        }, true $(, $pkey $pval)*);
                    )*)?
                    $crate::Signature {
                        inputs,
                        outputs,
                        params,
                        resources: $crate::__fluent_or_empty!($($resources)?),
                        builtins: $crate::__fluent_or_empty!($($builtins)?),
                    }
                }

                #[allow(unused_mut, clippy::vec_init_then_push)]
                fn port_docs() -> ::std::vec::Vec<$crate::declare::PortDoc> {
                    let mut docs = ::std::vec::Vec::new();
                    $($( docs.push($crate::__port_doc!(
                        Input, $crate::builder::port_name(::core::stringify!($iname)), false,
                        <$ity as $crate::fluent::PortType>::TYPE.name(), [$($ikey)*], [$($idoc),*]
                    )); )*)?
                    $($( docs.push($crate::__port_doc!(
                        Input, $crate::per_light_names!($liname)[0], true,
                        <$lity as $crate::fluent::PortType>::TYPE.name(), [$($likey)*], [$($lidoc),*]
                    )); )*)?
                    $($( docs.push($crate::__port_doc!(
                        Output, $crate::builder::port_name(::core::stringify!($oname)), false,
                        <$oty as $crate::fluent::PortType>::TYPE.name(), [$($okey)*], [$($odoc),*]
                    )); )*)?
                    $($( docs.push($crate::__port_doc!(
                        Output, $crate::per_light_names!($loname)[0], true,
                        <$loty as $crate::fluent::PortType>::TYPE.name(), [$($lokey)*], [$($lodoc),*]
                    )); )*)?
                    $($( docs.push($crate::__port_doc!(
                        Param, $crate::builder::port_name(::core::stringify!($pname)), false,
                        <$pty as $crate::fluent::ParamKind>::NAME, [$($pkey)*], [$($pdoc),*]
                    )); )*)?
                    docs
                }

                fn handle(slot: $crate::fluent::NodeSlot<'_, Self>) -> $handle<'_> {
                    $handle {
                        $($( $oname: slot.output($crate::builder::port_name(::core::stringify!($oname))), )*)?
                        $($(
                            $loname: {
                                let names = $crate::per_light_names!($loname);
                                ::core::array::from_fn(|index| slot.output(names[index]))
                            },
                        )*)?
                        slot,
                    }
                }
            }
        };

        #[allow(dead_code)]
        impl<'m> $handle<'m> {
            $($(
                $(#[doc = $idoc])*
                #[doc = ::core::concat!("Connects input `", ::core::stringify!($iname), "`.")]
                pub fn $iname(
                    self,
                    source: impl $crate::fluent::Feed<'m, $ity>,
                ) -> Self {
                    self.slot.connect($crate::builder::port_name(::core::stringify!($iname)), source);
                    self
                }
            )*)?
            $($(
                $(#[doc = $lidoc])*
                #[doc = ::core::concat!(
                    "Connects input `", ::core::stringify!($liname), "<index>` (`",
                    ::core::stringify!($liname), "0`..)."
                )]
                pub fn $liname(
                    self,
                    index: u8,
                    source: impl $crate::fluent::Feed<'m, $lity>,
                ) -> Self {
                    // An index past the node's lights names no port: the linker reports it.
                    let port = ::std::format!("{}{index}", ::core::stringify!($liname));
                    self.slot.connect(&port, source);
                    self
                }
            )*)?
            $($(
                $(#[doc = $pdoc])*
                #[doc = ::core::concat!("Sets parameter `", ::core::stringify!($pname), "`.")]
                pub fn $pname(self, value: impl $crate::fluent::ParamArg<$pty>) -> Self {
                    self.slot.set_param(
                        $crate::builder::port_name(::core::stringify!($pname)),
                        $crate::fluent::ParamArg::param_value(value),
                    );
                    self
                }
            )*)?
            /// Gives the node an id (errors and the reflection name it).
            pub fn named(self, id: &str) -> Self {
                self.slot.rename(id);
                self
            }
            /// Changes the node's options (`|n| n.with_lod(...)`); connections and parameters stay.
            pub fn with(mut self, f: impl FnOnce($node) -> $node) -> Self {
                self.slot.replace(f);
                self
            }
            /// The node in the builder's graph.
            pub fn slot(&self) -> &$crate::fluent::NodeSlot<'m, $node> {
                &self.slot
            }
        }
    };
}

/// A typed port view: struct `$view` with one `$token` field per port (an array per per-light
/// port) and its value, `$view::NAMES`.
#[doc(hidden)]
#[macro_export]
macro_rules! __port_view {
    ($view:ident, $token:ident, [$($name:ident : $ty:ty),*], [$($light:ident : $lty:ty),*]) => {
        #[derive(Debug, Clone, Copy)]
        #[doc(hidden)]
        // A port the node's code reads by a run-time name leaves its field unread.
        #[allow(dead_code)]
        pub struct $view {
            $( pub $name: $crate::builder::$token<$ty>, )*
            $( pub $light: [
                $crate::builder::$token<$lty>;
                $crate::signature::MAX_LIGHTS as usize
            ], )*
        }
        impl $view {
            const NAMES: $view = $view {
                $( $name: $crate::builder::$token::new(
                    $crate::builder::port_name(::core::stringify!($name))
                ), )*
                $( $light: $crate::builder::$token::each($crate::per_light_names!($light)), )*
            };
        }
    };
}

/// One declared port's [`PortDoc`](crate::declare::PortDoc).
#[doc(hidden)]
#[macro_export]
macro_rules! __port_doc {
    ($role:ident, $name:expr, $per_light:expr, $ty:expr, [$($key:ident)*], [$($doc:literal),*]) => {
        $crate::declare::PortDoc {
            role: $crate::declare::PortRole::$role,
            name: $name,
            per_light: $per_light,
            ty: $ty,
            typed_by_options: $crate::__fluent_has!(ty: $($key)*),
            conditional: $crate::__fluent_has!(when: $($key)*),
            doc: $crate::declare::doc_line(&[$($doc),*]),
        }
    };
}

/// Whether a port's keys hold `when` (a port only some options have) or `ty` (a type the
/// options choose): `__fluent_has!(when: keys..)`.
#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_has {
    (when: when $($rest:ident)*) => {
        true
    };
    (ty: ty $($rest:ident)*) => {
        true
    };
    ($want:ident:) => {
        false
    };
    ($want:ident: $other:ident $($rest:ident)*) => {
        $crate::__fluent_has!($want: $($rest)*)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_default {
    () => {
        $crate::InputDefault::Required
    };
    ($e:expr) => {
        $crate::fluent::IntoDefault::into_default($e)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_or_empty {
    () => {
        ::std::vec::Vec::new()
    };
    ($e:expr) => {
        $e
    };
}

/// Pushes `spec` onto `list` unless `include` or a `when` key says otherwise, after the keys.
#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_push {
    ($list:ident, $spec:expr, $include:expr $(, $key:ident $val:expr)*) => {{
        let mut spec = $spec;
        let mut include = $include;
        $( $crate::__fluent_key!(spec, include, $key $val); )*
        if include {
            $list.push(spec);
        }
    }};
}

/// For each light `index < count`, pushes each spec (which may read `index`) as
/// [`__fluent_push!`] does.
#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_per_light {
    ($list:ident, $index:ident < $count:expr, $([$spec:expr] $($key:ident $val:expr),*;)*) => {
        for $index in 0..u8::min($count, $crate::signature::MAX_LIGHTS) {
            $( $crate::__fluent_push!($list, $spec, true $(, $key $val)*); )*
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_key {
    ($spec:ident, $include:ident, when $e:expr) => {
        $include = $include && $e;
    };
    ($spec:ident, $include:ident, domain $e:expr) => {
        $spec.domain = $e;
    };
    ($spec:ident, $include:ident, scene $e:expr) => {
        $spec.scene = ::core::option::Option::Some($e);
    };
    ($spec:ident, $include:ident, ty $e:expr) => {
        $spec.ty = $e;
    };
}

/// The port names `name0`, `name1`, .. of a per-light port `name`, one per light the frame
/// block holds (`[&str; MAX_LIGHTS]`): the one home of those names, for
/// [`node_ports!`](crate::node_ports)'s `per_light_*` sections and the nodes that read the
/// ports back (`b.input(LIGHTS[i])`).
///
/// ```
/// const LIGHTS: [&str; 4] = shadeloom_core::per_light_names!(light_color);
/// assert_eq!(LIGHTS, ["light_color0", "light_color1", "light_color2", "light_color3"]);
/// ```
#[macro_export]
macro_rules! per_light_names {
    ($name:ident) => {{
        // Sized by MAX_LIGHTS: a change of it fails to compile here until the list follows.
        const NAMES: [&str; $crate::signature::MAX_LIGHTS as usize] = [
            ::core::concat!(::core::stringify!($name), "0"),
            ::core::concat!(::core::stringify!($name), "1"),
            ::core::concat!(::core::stringify!($name), "2"),
            ::core::concat!(::core::stringify!($name), "3"),
        ];
        NAMES
    }};
}
