kind: affine
? :