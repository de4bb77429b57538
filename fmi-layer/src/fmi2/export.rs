//! The `export_fmi2!` macro emitting the C entry points of a cdylib, from the one list of
//! functions ([`crate::common::functions`]).

/// Emit `#[no_mangle] extern "C"` definitions of all 44 FMI 2.0 functions (common, co-simulation
/// and Model Exchange) for the model type, each delegating to [`crate::fmi2::abi`]. Invoke once
/// per cdylib: `fmi_layer::export_fmi2!(MyModel);`. `export_fmi2!(MyModel, check_signatures:
/// fmi_sys::fmi2)` also checks each signature at compile time against the bindings a bindgen
/// crate made from the official headers (the tests do; the cdylibs do not link `fmi-sys`).
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__fmi_functions!([$crate::__fmi2_emit] [$model] []);
    };
    ($model:ty, check_signatures: $($sys:ident)::+) => {
        $crate::__fmi_functions!([$crate::__fmi2_emit] [$model] [$($sys)::+]);
    };
}

/// The body of [`export_fmi2!`]: the list's FMI 2.0 functions as forwarders.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_emit {
    ([[$model:ty] [$($sys:tt)*]] fmi2 {
        free { $(fn $f:ident ($($fa:ident : $ft:ty),*) $(-> $fr:ty)? $fb:block)* }
        instance { $($v:ident = fn $n:ident ($($a:ident : $t:ty),*) $(-> $r:ty)? [$($s:ident),*] $o:ident $l:ident $b:block)* }
    } fmi3 $other:tt) => {
        const _: () = {
            #[allow(unused_imports)]
            use $crate::fmi2::abi;
            use $crate::ffi::*;
            type M = $model;
            $(
                #[unsafe(no_mangle)]
                #[allow(non_snake_case, unused_unsafe, unused_braces)]
                pub unsafe extern "C" fn $f($($fa: $ft),*) $(-> $fr)? {
                    // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                    unsafe { $fb }
                }
            )*
            $(
                #[unsafe(no_mangle)]
                #[allow(non_snake_case, unused_unsafe, unused_braces)]
                pub unsafe extern "C" fn $n($($a: $t),*) $(-> $r)? {
                    #[allow(dead_code)]
                    const F: $crate::Function = $crate::Function::$v;
                    // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                    unsafe { $b }
                }
            )*
            $crate::__fmi_signature_checks!([$($sys)*] Fmi2Binding; $($f($($ft),*) $(-> $fr)?;)* $($n($($t),*) $(-> $r)?;)*);
        };
    };
}
