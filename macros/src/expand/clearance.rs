//! The builder calls of the clearance items.

use super::{num, scope, vec3_or_zero};
use crate::model::clearance::{Avoid, Shape};
use crate::model::{Name, Num, Spec, Vec3};
use proc_macro2::TokenStream;
use quote::quote;

fn string(s: &str) -> TokenStream {
    quote!(::std::string::String::from(#s))
}

fn expr(n: &Num) -> TokenStream {
    num(n)
}

fn v3(v: &Option<Vec3>) -> TokenStream {
    vec3_or_zero(v)
}

fn pairs(list: &[(Name, Name)]) -> TokenStream {
    let items = list.iter().map(|(a, b)| {
        let (a, b) = (string(&a.value), string(&b.value));
        quote!((#a, #b))
    });
    quote!(::std::vec![#(#items),*])
}

/// The builder calls of the clearance items on the problem `p`, in this order: obstacles,
/// collision shapes, then the `avoid` constraints.
pub fn expand(spec: &Spec, p: &proc_macro2::Ident) -> Vec<TokenStream> {
    let mut out = Vec::new();
    for o in &spec.obstacles {
        let name = &o.name.value;
        let (xyz, rpy, size) = (
            v3(&Some(o.xyz.clone())),
            v3(&o.rpy),
            v3(&Some(o.size.clone())),
        );
        out.push(
            quote!(#p.obstacle(::mcmotion::problem::Obstacle::new(#name, #xyz, #rpy, #size));),
        );
    }
    let g = quote!(::mcmotion::core::model::Geometry);
    for c in &spec.collisions {
        let link = string(&c.link.value);
        let geometry = match &c.shape {
            Shape::Sphere(r) => {
                let r = expr(r);
                quote!(#g::Sphere { radius: #r })
            }
            Shape::Capsule(r, l) => {
                let (r, l) = (expr(r), expr(l));
                quote!(#g::Capsule { radius: #r, length: #l })
            }
            Shape::Cylinder(r, l) => {
                let (r, l) = (expr(r), expr(l));
                quote!(#g::Cylinder { radius: #r, length: #l })
            }
            Shape::Box(s) => {
                let s = v3(&Some(s.clone()));
                quote!(#g::Box { size: #s })
            }
        };
        let (at, rpy) = (v3(&c.at), v3(&c.rpy));
        out.push(quote!(#p.collision(::mcmotion::problem::CollisionShape {
            link: #link,
            geometry: #geometry,
            origin: ::mcmotion::core::Placement::from_xyz_rpy(#at, #rpy),
        });));
    }
    let cs = quote!(::mcmotion::problem::ConstraintSpec);
    for a in &spec.avoids {
        let c = match a {
            Avoid::With {
                link,
                other,
                min,
                during,
            } => {
                let (link, with, min) = (string(&link.value), string(&other.value), expr(min));
                let scope = scope(during);
                quote!(#cs::Avoid { link: #link, with: #with, min: #min, scope: #scope })
            }
            Avoid::Itself {
                min,
                pairs: chosen,
                except,
                during,
            } => {
                let min = min
                    .as_ref()
                    .map_or_else(|| quote!(::mcmotion::problem::SELF_CLEARANCE), expr);
                let chosen = match chosen {
                    Some(list) => {
                        let l = pairs(list);
                        quote!(::std::option::Option::Some(#l))
                    }
                    None => quote!(::std::option::Option::None),
                };
                let (except, scope) = (pairs(except), scope(during));
                quote!(#cs::AvoidSelf { min: #min, pairs: #chosen, except: #except, scope: #scope })
            }
        };
        out.push(quote!(#p.constrain(#c);));
    }
    out
}
