# The per-tick protocol's messages as plain C++ values (messages.hpp): what the
# three processes' state machines take and send, and what idl/ converts to and
# from the topics' types. Header-only.
add_library(swarm_protocol INTERFACE)
target_include_directories(swarm_protocol INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(swarm_protocol INTERFACE swarm_evidence)
