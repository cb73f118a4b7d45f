"""The one exception the orchestrator stops with: a message for the user and the exit code it means."""

EXIT_OK = 0
EXIT_RUNTIME_FAILURE = 1
EXIT_USAGE_ERROR = 2
EXIT_PEER_ERROR = 3

EXIT_MEANINGS = {
    EXIT_OK: "ok",
    EXIT_RUNTIME_FAILURE: "numerical or runtime failure",
    EXIT_USAGE_ERROR: "usage or scenario error",
    EXIT_PEER_ERROR: "protocol or peer error",
}


class OrchestratorError(Exception):
    def __init__(self, message, code=EXIT_USAGE_ERROR):
        super().__init__(message)
        self.code = code
