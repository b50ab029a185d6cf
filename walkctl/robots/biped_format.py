"""The format version of the generated biped modules, below the generator (:mod:`.biped_codegen`, which puts
it in the cache key) and the printer (:mod:`.biped_symbolic`, which prints it in their header)."""

#: the format of the generated modules, printed in their header.  The cache key covers the generator's source
#: text (:func:`.biped_codegen.generator_fingerprint`), so an edit of a template or of the derivation regenerates
#: every model without a bump; bump it to mark a change of the generated modules' interface in their header
GENERATOR_VERSION = 5
