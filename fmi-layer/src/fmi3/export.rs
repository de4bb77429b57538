//! The `export_fmi3!` macro emitting the FMI 3.0 C entry points of a cdylib, from the one list of
//! functions ([`crate::common::functions`]).

/// Emit `#[no_mangle] extern "C"` definitions of all 75 FMI 3.0 functions (common,
/// Model Exchange, Co-Simulation, and the refusing Scheduled Execution ones) for the model type,
/// each delegating to [`crate::fmi3::abi`]. Invoke once per cdylib, beside
/// [`crate::export_fmi2!`]: `fmi_layer::export_fmi3!(MyModel);`. A Co-Simulation-only model
/// refuses fmi3InstantiateModelExchange. `export_fmi3!(MyModel, check_signatures: some::bindings)`
/// also checks each signature at compile time against the `fmi3*TYPE` definitions of a bindgen
/// crate made from the official headers.
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::__fmi_functions!([$crate::__fmi3_emit] [$model] []);
    };
    ($model:ty, check_signatures: $($sys:ident)::+) => {
        $crate::__fmi_functions!([$crate::__fmi3_emit] [$model] [$($sys)::+]);
    };
}

/// The body of [`export_fmi3!`]: the list's FMI 3.0 functions as forwarders.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_emit {
    ([[$model:ty] [$($sys:tt)*]] fmi2 $other:tt fmi3 {
        free { $(fn $f:ident ($($fa:ident : $ft:ty),*) $(-> $fr:ty)? $fb:block)* }
        instance { $($v:ident = fn $n:ident ($($a:ident : $t:ty),*) $(-> $r:ty)? [$($s:ident),*] $o:ident $l:ident $b:block)* }
    }) => {
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi3::abi;
            use $crate::ffi::*;
            #[allow(unused_imports)]
            use $crate::{Function, Interface};
            type M = $model;
            $(
                #[unsafe(no_mangle)]
                #[allow(non_snake_case, unused_unsafe, unused_braces)]
                pub unsafe extern "C" fn $f($($fa: $ft),*) $(-> $fr)? {
                    // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                    unsafe { $fb }
                }
            )*
            $(
                #[unsafe(no_mangle)]
                #[allow(non_snake_case, unused_unsafe, unused_braces)]
                pub unsafe extern "C" fn $n($($a: $t),*) $(-> $r)? {
                    #[allow(dead_code)]
                    const F: Function = Function::$v;
                    // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                    unsafe { $b }
                }
            )*
            $crate::__fmi_signature_checks!([$($sys)*] Fmi3Binding; $($f($($ft),*) $(-> $fr)?;)* $($n($($t),*) $(-> $r)?;)*);
        };
    };
}
