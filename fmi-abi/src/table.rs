//! The table machinery: one declaration of a standard's functions gives a struct whose fields
//! are resolved by their C names from a loaded library.

use std::fmt;

use libloading::Library;

/// A symbol the table needs and the library does not export.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissingSymbol {
    /// The C name, e.g. `fmi3DoStep`.
    pub symbol: &'static str,
}

impl fmt::Display for MissingSymbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the binary does not export `{}`", self.symbol)
    }
}

impl std::error::Error for MissingSymbol {}

/// How a table holds the functions an FMU may leave out.
pub trait Presence {
    /// The field type of an optional function of type `F`.
    type Of<F: Copy>: Copy;
    /// The field of an optional function, from what the library had.
    fn take<F: Copy>(found: Option<F>, symbol: &'static str) -> Result<Self::Of<F>, MissingSymbol>;
}

/// Every function must be there: the fields are plain function pointers.
#[derive(Debug, Clone, Copy)]
pub struct Complete;

/// The functions a Co-Simulation FMU may leave out are `Option`s.
#[derive(Debug, Clone, Copy)]
pub struct AsDeclared;

impl Presence for Complete {
    type Of<F: Copy> = F;
    fn take<F: Copy>(found: Option<F>, symbol: &'static str) -> Result<F, MissingSymbol> {
        found.ok_or(MissingSymbol { symbol })
    }
}

impl Presence for AsDeclared {
    type Of<F: Copy> = Option<F>;
    fn take<F: Copy>(found: Option<F>, _: &'static str) -> Result<Option<F>, MissingSymbol> {
        Ok(found)
    }
}

/// Looks a symbol up and copies the function pointer out.
///
/// # Safety
/// `F` must be the function-pointer type the standard gives `name`; the pointer may only be
/// called while `library` stays loaded.
pub(crate) unsafe fn lookup<F: Copy>(library: &Library, name: &str) -> Option<F> {
    // SAFETY: forwarded to the caller. libloading appends the NUL itself when missing.
    unsafe { library.get::<F>(name.as_bytes()).ok().map(|s| *s) }
}

/// Declares a function table: `required` functions are plain fields in every presence,
/// `optional` ones follow the presence.
macro_rules! function_table {
    (
        $(#[$meta:meta])*
        pub struct $table:ident {
            required { $($(#[$rm:meta])* $rfield:ident: $rty:ty = $rname:literal,)* }
            optional { $($(#[$om:meta])* $ofield:ident: $oty:ty = $oname:literal,)* }
        }
    ) => {
        $(#[$meta])*
        pub struct $table<P: $crate::Presence = $crate::Complete> {
            $($(#[$rm])* pub $rfield: $rty,)*
            $($(#[$om])* pub $ofield: P::Of<$oty>,)*
        }

        impl<P: $crate::Presence> Clone for $table<P> {
            fn clone(&self) -> Self {
                *self
            }
        }

        impl<P: $crate::Presence> Copy for $table<P> {}

        impl<P: $crate::Presence> $table<P> {
            /// The C names of the functions every binary must export.
            pub const REQUIRED: &'static [&'static str] = &[$($rname),*];
            /// The C names of the functions this presence may find missing.
            pub const OPTIONAL: &'static [&'static str] = &[$($oname),*];

            /// Resolves every function of the table from `library`.
            ///
            /// # Safety
            /// `library` must be a binary of this standard: its symbols of these names are taken
            /// to have the standard's signatures. The table must not outlive `library`.
            pub unsafe fn resolve(library: &libloading::Library) -> Result<Self, $crate::MissingSymbol> {
                Ok(Self {
                    $($rfield: {
                        // SAFETY: the field's type is the standard's signature of the symbol.
                        let f: Option<$rty> = unsafe { $crate::table::lookup(library, $rname) };
                        f.ok_or($crate::MissingSymbol { symbol: $rname })?
                    },)*
                    $($ofield: {
                        // SAFETY: as above.
                        let f: Option<$oty> = unsafe { $crate::table::lookup(library, $oname) };
                        P::take(f, $oname)?
                    },)*
                })
            }
        }
    };
}

pub(crate) use function_table;
